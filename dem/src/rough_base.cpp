// Rough base: random discs at areal compacity phi_a = sum pi r^2 / (W L), relaxed to no
// overlap in the periodic plane (see rough_base.hpp). Units: m.
#include "granrt/dem/rough_base.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "granrt/errors.hpp"

namespace granrt::dem {

RoughBase build_rough_base(const DemParameters& p, Rng& rng) {
  RoughBase base;
  const SpeciesProperties& s = p.species[kBase];
  const double target = p.base_compacity * p.W * p.L;
  double area = 0;
  while (true) {
    const double r = 0.5 * s.diameter * (1.0 + s.polydispersity * (2.0 * rng.uniform() - 1.0));
    const double a = std::numbers::pi * r * r;
    if (area + a > target && (area + a - target) > (target - area)) break;  // nearest to the target
    base.grains.push_back({rng.uniform(0.0, p.W), rng.uniform(0.0, p.L), r});
    area += a;
    if (area >= target) break;
  }
  base.compacity = area / (p.W * p.L);

  // Relaxation on a periodic 2D cell grid of width >= 2 r_max.
  const double rmax = 0.5 * s.diameter * (1.0 + s.polydispersity);
  const int nx = std::max(1, static_cast<int>(std::floor(p.W / (2.0 * rmax))));
  const int ny = std::max(1, static_cast<int>(std::floor(p.L / (2.0 * rmax))));
  const double cw = p.W / nx, ch = p.L / ny;
  const double tol = 1e-9 * s.diameter;
  auto& g = base.grains;
  const std::size_t n = g.size();
  std::vector<int> head, next(n);
  for (int sweep = 0; sweep < 100000; ++sweep) {
    head.assign(static_cast<std::size_t>(nx) * ny, -1);
    for (std::size_t k = 0; k < n; ++k) {
      g[k].x -= std::floor(g[k].x / p.W) * p.W;
      g[k].y -= std::floor(g[k].y / p.L) * p.L;
      const int cx = std::min(nx - 1, static_cast<int>(g[k].x / cw));
      const int cy = std::min(ny - 1, static_cast<int>(g[k].y / ch));
      const int c = cx + nx * cy;
      next[k] = head[c];
      head[c] = static_cast<int>(k);
    }
    double worst = 0;
    for (std::size_t a = 0; a < n; ++a) {
      const int cx = std::min(nx - 1, static_cast<int>(g[a].x / cw));
      const int cy = std::min(ny - 1, static_cast<int>(g[a].y / ch));
      // Neighbour cells (each once, also when fewer than 3 cells fit).
      int kxs[3], kys[3], nkx = 0, nky = 0;
      for (int o = -1; o <= 1; ++o) {
        const int kx = ((cx + o) % nx + nx) % nx, ky = ((cy + o) % ny + ny) % ny;
        if (std::find(kxs, kxs + nkx, kx) == kxs + nkx) kxs[nkx++] = kx;
        if (std::find(kys, kys + nky, ky) == kys + nky) kys[nky++] = ky;
      }
      for (int iy = 0; iy < nky; ++iy)
        for (int ix = 0; ix < nkx; ++ix) {
          for (int b = head[kxs[ix] + nx * kys[iy]]; b >= 0; b = next[b]) {
            if (static_cast<std::size_t>(b) <= a) continue;
            double dx = g[a].x - g[b].x, dy = g[a].y - g[b].y;
            dx -= p.W * std::nearbyint(dx / p.W);
            dy -= p.L * std::nearbyint(dy / p.L);
            const double d2 = dx * dx + dy * dy, rs = g[a].r + g[b].r;
            if (d2 >= rs * rs) continue;
            const double d = std::sqrt(d2);
            const double ov = rs - d;
            worst = std::max(worst, ov);
            double ux, uy;
            if (d > 0) {
              ux = dx / d;
              uy = dy / d;
            } else {
              ux = 1;
              uy = 0;
            }
            const double push = 0.5 * ov * 1.001;  // slight over-relaxation
            g[a].x += push * ux;
            g[a].y += push * uy;
            g[b].x -= push * ux;
            g[b].y -= push * uy;
          }
        }
    }
    base.sweeps = sweep + 1;
    if (worst <= tol) {
      for (auto& q : g) {
        q.x -= std::floor(q.x / p.W) * p.W;
        q.y -= std::floor(q.y / p.L) * p.L;
        if (q.x >= p.W) q.x = 0;
        if (q.y >= p.L) q.y = 0;
      }
      return base;
    }
  }
  throw RunError("rough base: overlap relaxation did not converge at compacity " + std::to_string(base.compacity));
}

}  // namespace granrt::dem
