// Periodic wrap of x into [0, W) and y into [0, L) (m), counting images.
#include "granrt/dem/periodic_box.hpp"

#include <cmath>

namespace granrt::dem {

namespace {
inline void wrap_one(double& x, std::int32_t& image, double period) {
  if (x >= 0.0 && x < period) return;
  double k = std::floor(x / period);
  x -= k * period;
  if (x >= period) {  // round-off at the upper edge
    x -= period;
    k += 1.0;
  }
  if (x < 0.0) {
    x += period;
    k -= 1.0;
    if (x >= period) x = 0.0;  // |x| below round-off of the period
  }
  image += static_cast<std::int32_t>(k);
}
}  // namespace

void wrap_positions(Particles& p, const PeriodicBox& box) {
  for (std::size_t i = 0; i < p.n_moving; ++i) {
    wrap_one(p.x[i], p.image_x[i], box.W);
    wrap_one(p.y[i], p.image_y[i], box.L);
  }
}

}  // namespace granrt::dem
