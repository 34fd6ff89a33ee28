file(GLOB GRANRT_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(granrt ${GRANRT_APP_SOURCES})
target_link_libraries(granrt PRIVATE granrt_calibration granrt_continuum granrt_dem granrt_common granrt_warnings)
target_compile_definitions(granrt PRIVATE GRANRT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
