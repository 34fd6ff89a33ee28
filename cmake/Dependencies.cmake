# All third-party dependencies come from Debian packages (deps/debian-packages.txt).
find_package(PkgConfig REQUIRED)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)  # header-only; the run outputs' JSON

# PETSc 3.18 (Debian petsc-dev, OpenMPI build). Its .pc also pulls in what it links.
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc>=3.18)
# HDF5: the OpenMPI build that PETSc links (never the serial one).
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)

# SUNDIALS 6.4: ARKODE + serial and MPI-parallel N_Vectors + dense/band linear solvers.
find_library(SUNDIALS_ARKODE sundials_arkode REQUIRED)
find_library(SUNDIALS_NVECSERIAL sundials_nvecserial REQUIRED)
find_library(SUNDIALS_GENERIC sundials_generic)
foreach(comp sunlinsolspgmr sunlinsolpcg sunlinsolband sunmatrixband sunlinsoldense sunmatrixdense nvecpetsc nvecparallel)
  find_library(SUNDIALS_${comp} sundials_${comp} REQUIRED)
  list(APPEND SUNDIALS_EXTRA_LIBS ${SUNDIALS_${comp}})
endforeach()
find_path(SUNDIALS_INCLUDE_DIR arkode/arkode_arkstep.h REQUIRED)
add_library(granrt_sundials INTERFACE)
target_include_directories(granrt_sundials SYSTEM INTERFACE ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(granrt_sundials INTERFACE ${SUNDIALS_ARKODE} ${SUNDIALS_NVECSERIAL} ${SUNDIALS_EXTRA_LIBS})
if(SUNDIALS_GENERIC)
  target_link_libraries(granrt_sundials INTERFACE ${SUNDIALS_GENERIC})
endif()

# toml11 is header-only.
find_path(TOML11_INCLUDE_DIR toml.hpp PATHS /usr/include REQUIRED)
