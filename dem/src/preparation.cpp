// Random non-overlapping placement by random sequential insertion in a growing slab
// (see preparation.hpp). Units: m.
#include "granrt/dem/preparation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "granrt/errors.hpp"

namespace granrt::dem {

std::array<double, 3> slope_gravity(double g, double theta) {
  return {0.0, g * std::sin(theta), -g * std::cos(theta)};
}

namespace {
double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

/// Radii of one species until their volume is nearest to `volume`.
std::vector<double> draw_radii(const SpeciesProperties& s, double volume, Rng& rng) {
  std::vector<double> r;
  double v = 0;
  while (v < volume) {
    const double rk = 0.5 * s.diameter * (1.0 + s.polydispersity * (2.0 * rng.uniform() - 1.0));
    const double vk = sphere_volume(rk);
    if (v + vk - volume > volume - v) break;
    r.push_back(rk);
    v += vk;
  }
  return r;
}

/// Spatial hash of placed spheres (cell = 2 r_max), periodic in x and y.
class Occupancy {
 public:
  Occupancy(double W, double L, double cell) : W_(W), L_(L) {
    nx_ = std::max(1, static_cast<int>(std::floor(W / cell)));
    ny_ = std::max(1, static_cast<int>(std::floor(L / cell)));
    cw_ = W / nx_;
    ch_ = L / ny_;
    cz_ = cell;
  }
  bool free(double x, double y, double z, double r, const std::vector<PlacedGrain>& g) const {
    const int cx = cell_x(x), cy = cell_y(y);
    const long cz = cell_z(z);
    int kxs[3], kys[3], nkx = 0, nky = 0;
    for (int o = -1; o <= 1; ++o) {
      const int kx = ((cx + o) % nx_ + nx_) % nx_, ky = ((cy + o) % ny_ + ny_) % ny_;
      if (std::find(kxs, kxs + nkx, kx) == kxs + nkx) kxs[nkx++] = kx;
      if (std::find(kys, kys + nky, ky) == kys + nky) kys[nky++] = ky;
    }
    for (long oz = -1; oz <= 1; ++oz)
      for (int iy = 0; iy < nky; ++iy)
        for (int ix = 0; ix < nkx; ++ix) {
          auto it = cells_.find(key(kxs[ix], kys[iy], cz + oz));
          if (it == cells_.end()) continue;
          for (std::size_t k : it->second) {
            double dx = x - g[k].x, dy = y - g[k].y, dz = z - g[k].z;
            dx -= W_ * std::nearbyint(dx / W_);
            dy -= L_ * std::nearbyint(dy / L_);
            const double rs = r + g[k].r;
            if (dx * dx + dy * dy + dz * dz < rs * rs) return false;
          }
        }
    return true;
  }
  void add(std::size_t k, const PlacedGrain& q) { cells_[key(cell_x(q.x), cell_y(q.y), cell_z(q.z))].push_back(k); }

 private:
  int cell_x(double x) const { return std::min(nx_ - 1, std::max(0, static_cast<int>(x / cw_))); }
  int cell_y(double y) const { return std::min(ny_ - 1, std::max(0, static_cast<int>(y / ch_))); }
  long cell_z(double z) const { return static_cast<long>(std::floor(z / cz_)); }
  static long long key(int x, int y, long z) { return (static_cast<long long>(z) << 32) ^ (static_cast<long long>(y) << 16) ^ x; }
  double W_, L_, cw_, ch_, cz_;
  int nx_, ny_;
  std::unordered_map<long long, std::vector<std::size_t>> cells_;
};

/// Insert spheres of the given radii in the slab [zlo, zhi] (grows when insertion stalls).
void insert_slab(std::vector<PlacedGrain>& out, Occupancy& occ, std::int8_t species, const std::vector<double>& radii,
                 double W, double L, double zlo, double& zhi, double grow, Rng& rng) {
  for (double r : radii) {
    int attempts = 0;
    while (true) {
      const double x = rng.uniform(0.0, W), y = rng.uniform(0.0, L);
      const double z = rng.uniform(zlo + r, std::max(zlo + r, zhi - r));
      if (occ.free(x, y, z, r, out)) {
        out.push_back({species, r, x, y, z});
        occ.add(out.size() - 1, out.back());
        break;
      }
      if (++attempts % 200 == 0) zhi += grow;
    }
  }
}
}  // namespace

std::vector<PlacedGrain> random_placement(const DemParameters& p, Rng& rng, double z_bottom) {
  const double V = p.solid_fraction * p.W * p.L * p.H;
  const double Vl = p.large_fraction * V, Vs = V - Vl;
  // Draw all radii first (fixed order: small, then large), so the species counts do not
  // depend on how insertion proceeds.
  std::vector<double> rs = draw_radii(p.species[kSmall], Vs, rng);
  std::vector<double> rl = draw_radii(p.species[kLarge], Vl, rng);
  const double rmax = p.max_radius();
  Occupancy occ(p.W, p.L, 2.0 * rmax);
  std::vector<PlacedGrain> out;
  out.reserve(rs.size() + rl.size());
  const double area = p.W * p.L;
  double vs = 0, vl = 0;
  for (double r : rs) vs += sphere_volume(r);
  for (double r : rl) vl += sphere_volume(r);
  const double grow = 0.5 * p.species[kSmall].diameter;
  if (p.initial_kind == "two_layer") {
    double top_s = z_bottom + vs / (p.placement_fraction * area) + 2.0 * p.species[kSmall].diameter;
    insert_slab(out, occ, kSmall, rs, p.W, p.L, z_bottom, top_s, grow, rng);
    double zlo = top_s;
    double top_l = zlo + vl / (p.placement_fraction * area) + 2.0 * p.species[kLarge].diameter;
    insert_slab(out, occ, kLarge, rl, p.W, p.L, zlo, top_l, grow, rng);
  } else {
    double top = z_bottom + (vs + vl) / (p.placement_fraction * area) + 2.0 * p.species[kLarge].diameter;
    insert_slab(out, occ, kLarge, rl, p.W, p.L, z_bottom, top, grow, rng);
    insert_slab(out, occ, kSmall, rs, p.W, p.L, z_bottom, top, grow, rng);
  }
  if (out.empty()) throw InputError("dem: the case holds no particles (H, W, L or solid_fraction too small)");
  return out;
}

}  // namespace granrt::dem
