#pragma once
// How the DEM's layer statistics bin the solid volume (phi, c) into layers: the /layers
// attribute phi_method of data.h5 (written by dem/layer_statistics.hpp, read by the
// calibration's packing samples). Files without it bin grains by their centres.
namespace granrt {

/// Every grain adds its exact sphere-slab overlap volume to every layer it intersects.
inline constexpr const char* kLayerPhiMethodOverlap = "sphere_slab_overlap";

}  // namespace granrt
