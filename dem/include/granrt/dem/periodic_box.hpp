#pragma once
// The periodic box: x in [0, W) (across), y in [0, L) (downslope), z open (the base
// centres at z = 0, open top). A pair's periodic image is encoded in one byte:
// code = (s_x + 1) + 3 (s_y + 1) for image offsets s_x, s_y in {-1, 0, 1} of the
// second particle; the separation r_i - r_j then gains (-s_x W, -s_y L).
#include <array>
#include <cstdint>

#include "granrt/dem/particles.hpp"

namespace granrt::dem {

struct PeriodicBox {
  double W = 0, L = 0;  ///< m

  std::array<double, 9> shift_x() const {
    std::array<double, 9> s{};
    for (int c = 0; c < 9; ++c) s[c] = -static_cast<double>(c % 3 - 1) * W;
    return s;
  }
  std::array<double, 9> shift_y() const {
    std::array<double, 9> s{};
    for (int c = 0; c < 9; ++c) s[c] = -static_cast<double>(c / 3 - 1) * L;
    return s;
  }
  static constexpr std::uint8_t code(int sx, int sy) { return static_cast<std::uint8_t>((sx + 1) + 3 * (sy + 1)); }
  static constexpr std::uint8_t kNoShift = 4;
};

/// Wrap the moving particles' x into [0, W) and y into [0, L), counting the wraps in
/// image_x, image_y (the unwrapped position is x + image_x W). Called at list rebuilds only,
/// so that the pair image codes stay valid between rebuilds.
void wrap_positions(Particles& p, const PeriodicBox& box);

}  // namespace granrt::dem
