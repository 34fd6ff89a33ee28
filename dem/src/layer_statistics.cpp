// Per-species layer statistics for the calibration (see layer_statistics.hpp).
#include "granrt/dem/layer_statistics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "granrt/dem/engine.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"

namespace granrt::dem {

namespace {
constexpr int kGroups = 3;  // small, large, all
const char* const kGroupNames[kGroups] = {"small", "large", "all"};

// Accumulators of one group in one layer (vol, vol_large: overlap volumes of the grains with
// the layer; every other sum bins a grain by its centre).
struct Acc {
  double count = 0, vol = 0, vol_large = 0, mass = 0;
  std::array<double, 3> mv{0, 0, 0};
  std::array<double, 4> mvv{0, 0, 0, 0};  ///< xx, yy, zz, yz
  std::array<double, 4> w{0, 0, 0, 0};    ///< contact moments xx, yy, zz, yz (symmetrised)
  double nd = 0, dx = 0, dz = 0, dx2 = 0, dz2 = 0;
};
}  // namespace

double sphere_slab_volume(double zc, double r, double a, double b) {
  const double lo = std::max(a, zc - r), hi = std::min(b, zc + r);
  if (!(hi > lo)) return 0.0;
  // pi * integral_lo^hi (r^2 - (z - zc)^2) dz
  const double u = hi - zc, l = lo - zc;
  return std::numbers::pi * (r * r * (hi - lo) - (u * u * u - l * l * l) / 3.0);
}

const std::vector<std::string>& LayerStatistics::groups() {
  static const std::vector<std::string> g(kGroupNames, kGroupNames + kGroups);
  return g;
}

std::vector<std::string> LayerStatistics::quantities(const std::string& group) {
  std::vector<std::string> q = {"count", "phi", "vx", "vy", "vz", "dx_mean", "dz_mean", "msd_x", "msd_z", "sxx",
                                "syy", "szz", "syz", "p", "tau", "shear_rate", "inertial_number"};
  if (group == "all") {
    q.push_back("c");
    q.push_back("mu");
  }
  return q;
}

LayerStatistics::LayerStatistics(const DemParameters& p, double z_top, int n_layers)
    : par_(p), z_top_(z_top), h_(z_top / n_layers), n_(n_layers) {
  if (n_layers < 1 || !(z_top > 0)) throw InputError("layer statistics need at least one layer of positive thickness");
  for (const auto& g : groups())
    for (const auto& q : quantities(g)) data_[g + "/" + q];
}

void LayerStatistics::record(double t, const Engine& e, const std::vector<double>& W) {
  const Particles& p = e.particles();
  const std::size_t n = static_cast<std::size_t>(n_);
  std::vector<std::array<Acc, kGroups>> acc(n);
  auto layer_of = [&](double z) -> long { return z >= 0 && z < z_top_ ? static_cast<long>(z / h_) : -1; };
  auto sym = [&](std::size_t i, int a, int b) { return 0.5 * (W[9 * i + 3 * a + b] + W[9 * i + 3 * b + a]); };

  // Displacement reference by permanent id.
  std::vector<std::int64_t> slot;
  if (have_ref_) {
    std::int64_t max_id = 0;
    for (std::int64_t id : ref_id_) max_id = std::max(max_id, id);
    slot.assign(static_cast<std::size_t>(max_id) + 1, -1);
    for (std::size_t r = 0; r < ref_id_.size(); ++r) slot[static_cast<std::size_t>(ref_id_[r])] = static_cast<std::int64_t>(r);
  }
  std::vector<std::int64_t> new_id;
  std::vector<double> new_x, new_z;
  new_id.reserve(p.n_moving);
  new_x.reserve(p.n_moving);
  new_z.reserve(p.n_moving);
  last_displacements_.clear();

  for (std::size_t i = 0; i < p.size(); ++i) {
    const long k = layer_of(p.z[i]);
    const bool moving = i < p.n_moving;
    const int s = p.species[i];
    const int gs[2] = {moving ? s : -1, 2};
    if (moving) {
      const auto u = e.unwrapped_position(i);
      new_id.push_back(p.id[i]);
      new_x.push_back(u[0]);
      new_z.push_back(u[2]);
      if (have_ref_ && static_cast<std::size_t>(p.id[i]) < slot.size() && slot[static_cast<std::size_t>(p.id[i])] >= 0) {
        const std::size_t r = static_cast<std::size_t>(slot[static_cast<std::size_t>(p.id[i])]);
        last_displacements_.push_back({ref_x_[r], ref_z_[r], u[0] - ref_x_[r], u[2] - ref_z_[r], s == kLarge});
        const long k0 = layer_of(ref_z_[r]);
        if (k0 >= 0) {
          const double dx = u[0] - ref_x_[r], dz = u[2] - ref_z_[r];
          for (int g : gs) {
            if (g < 0) continue;
            Acc& a = acc[static_cast<std::size_t>(k0)][static_cast<std::size_t>(g)];
            a.nd += 1;
            a.dx += dx;
            a.dz += dz;
            a.dx2 += dx * dx;
            a.dz2 += dz * dz;
          }
        }
      }
    }
    if (moving) {
      // Solid volume: the exact overlap of the sphere with each layer it intersects, so that a
      // layered packing of large grains (d_l = 2 h) does not alternate full and empty layers.
      const double r = p.radius[i];
      const long k_lo = std::max(0L, static_cast<long>(std::floor((p.z[i] - r) / h_)));
      const long k_hi = std::min(static_cast<long>(n_) - 1, static_cast<long>(std::floor((p.z[i] + r) / h_)));
      for (long kk = k_lo; kk <= k_hi; ++kk) {
        const double V = sphere_slab_volume(p.z[i], r, kk * h_, (kk + 1) * h_);
        for (int g : gs) {
          if (g < 0) continue;
          Acc& a = acc[static_cast<std::size_t>(kk)][static_cast<std::size_t>(g)];
          a.vol += V;
          if (s == kLarge) a.vol_large += V;
        }
      }
    }
    if (k < 0) continue;
    const double wv[4] = {sym(i, 0, 0), sym(i, 1, 1), sym(i, 2, 2), sym(i, 1, 2)};
    for (int g : gs) {
      if (g < 0) continue;
      Acc& a = acc[static_cast<std::size_t>(k)][static_cast<std::size_t>(g)];
      for (int c = 0; c < 4; ++c) a.w[c] += wv[c];
      if (!moving) continue;
      const double m = p.mass[i];
      const double v[3] = {p.vx[i], p.vy[i], p.vz[i]};
      a.count += 1;
      a.mass += m;
      for (int c = 0; c < 3; ++c) a.mv[c] += m * v[c];
      a.mvv[0] += m * v[0] * v[0];
      a.mvv[1] += m * v[1] * v[1];
      a.mvv[2] += m * v[2] * v[2];
      a.mvv[3] += m * v[1] * v[2];
    }
  }

  const double Vl = par_.W * par_.L * h_;
  std::array<std::map<std::string, std::vector<double>>, kGroups> row;
  for (int g = 0; g < kGroups; ++g)
    for (const auto& q : quantities(kGroupNames[g])) row[g][q].assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    for (int g = 0; g < kGroups; ++g) {
      const Acc& a = acc[k][static_cast<std::size_t>(g)];
      auto& r = row[g];
      r["count"][k] = a.count;
      r["phi"][k] = a.vol / Vl;
      if (g == 2) r["c"][k] = a.vol > 0 ? a.vol_large / a.vol : 0.0;
      double u[3] = {0, 0, 0};
      if (a.mass > 0)
        for (int c = 0; c < 3; ++c) u[c] = a.mv[c] / a.mass;
      r["vx"][k] = u[0];
      r["vy"][k] = u[1];
      r["vz"][k] = u[2];
      if (a.nd > 0) {
        r["dx_mean"][k] = a.dx / a.nd;
        r["dz_mean"][k] = a.dz / a.nd;
        r["msd_x"][k] = a.dx2 / a.nd;
        r["msd_z"][k] = a.dz2 / a.nd;
      }
      // Kinetic flux relative to the group mean: sum m v_a v_b - M u_a u_b.
      const double kin[4] = {a.mvv[0] - a.mass * u[0] * u[0], a.mvv[1] - a.mass * u[1] * u[1],
                             a.mvv[2] - a.mass * u[2] * u[2], a.mvv[3] - a.mass * u[1] * u[2]};
      const char* names[4] = {"sxx", "syy", "szz", "syz"};
      for (int c = 0; c < 4; ++c) r[names[c]][k] = (a.w[c] + kin[c]) / Vl;
      r["p"][k] = (r["sxx"][k] + r["syy"][k] + r["szz"][k]) / 3.0;
      r["tau"][k] = -r["syz"][k];  // compression-positive: syz < 0 for flow down y
      if (g == 2) r["mu"][k] = r["p"][k] > 0 ? r["tau"][k] / r["p"][k] : 0.0;
    }
  // Shear rate and inertial number (needs the neighbouring layers).
  for (int g = 0; g < kGroups; ++g) {
    auto& r = row[g];
    const auto& cnt = r["count"];
    const auto& vy = r["vy"];
    for (std::size_t k = 0; k < n; ++k) {
      if (cnt[k] == 0) continue;
      const bool lo = k > 0 && cnt[k - 1] > 0, hi = k + 1 < n && cnt[k + 1] > 0;
      double gd = 0;
      if (lo && hi) gd = (vy[k + 1] - vy[k - 1]) / (2 * h_);
      else if (hi) gd = (vy[k + 1] - vy[k]) / h_;
      else if (lo) gd = (vy[k] - vy[k - 1]) / h_;
      r["shear_rate"][k] = gd;
      const double p_all = row[2]["p"][k];
      // A species group: its own grains (c = 0 or 1); the mixture: its local c.
      const double c = g == kSmall ? 0.0 : g == kLarge ? 1.0 : row[2]["c"][k];
      r["inertial_number"][k] = par_.mixture.inertial_number(gd, p_all, c);
    }
  }
  for (int g = 0; g < kGroups; ++g)
    for (auto& [q, v] : row[g]) {
      auto& dst = data_[std::string(kGroupNames[g]) + "/" + q];
      dst.insert(dst.end(), v.begin(), v.end());
    }
  interval_.push_back(have_ref_ ? t - ref_t_ : 0.0);
  t_.push_back(t);
  ref_id_ = std::move(new_id);
  ref_x_ = std::move(new_x);
  ref_z_ = std::move(new_z);
  ref_t_ = t;
  have_ref_ = true;
}

std::vector<double> LayerStatistics::row(const std::string& group, const std::string& quantity, std::size_t k) const {
  const auto it = data_.find(group + "/" + quantity);
  if (it == data_.end() || k >= t_.size()) throw std::out_of_range("LayerStatistics::row: " + group + "/" + quantity);
  const auto b = it->second.begin() + static_cast<std::ptrdiff_t>(k * static_cast<std::size_t>(n_));
  return std::vector<double>(b, b + n_);
}

void LayerStatistics::write(H5File& f, const std::string& group) const {
  if (t_.empty()) return;
  std::vector<double> z(static_cast<std::size_t>(n_));
  for (int k = 0; k < n_; ++k) z[static_cast<std::size_t>(k)] = (k + 0.5) * h_;
  f.write(group + "/t", t_, {t_.size()});
  f.write(group + "/interval_s", interval_, {interval_.size()});
  f.write(group + "/z", z, {z.size()});
  f.write_attribute(group, "thickness_m", h_);
  // How phi and c were binned: readers of older files (grains binned by centre, which
  // alternates with the packing's layering) must be able to tell (calibration packing_samples.hpp).
  f.write_attribute(group, "phi_method", std::string(kLayerPhiMethodOverlap));
  for (const auto& [name, v] : data_) f.write(group + "/" + name, v, {t_.size(), static_cast<std::size_t>(n_)});
}

void LayerStatistics::write_checkpoint(H5File& f) const {
  write(f, "/layers");
  if (!have_ref_) return;
  f.write("/layers_reference/id", ref_id_, {ref_id_.size()});
  f.write("/layers_reference/x", ref_x_, {ref_x_.size()});
  f.write("/layers_reference/z", ref_z_, {ref_z_.size()});
  f.write_attribute("/layers_reference", "t", ref_t_);
}

void LayerStatistics::read_checkpoint(const H5File& f) {
  t_.clear();
  interval_.clear();
  for (auto& [name, v] : data_) v.clear();
  have_ref_ = false;
  if (!f.exists("/layers/t")) return;
  t_ = f.read("/layers/t");
  interval_ = f.read("/layers/interval_s");
  const auto z = f.read("/layers/z");
  if (z.size() != static_cast<std::size_t>(n_) || interval_.size() != t_.size())
    throw InputError("checkpoint: /layers does not match the case's layer grid");
  for (auto& [name, v] : data_) {
    v = f.read("/layers/" + name);
    if (v.size() != t_.size() * static_cast<std::size_t>(n_))
      throw InputError("checkpoint: /layers/" + name + " has the wrong size");
  }
  if (f.exists("/layers_reference/id")) {
    ref_id_ = f.read_int64("/layers_reference/id");
    ref_x_ = f.read("/layers_reference/x");
    ref_z_ = f.read("/layers_reference/z");
    ref_t_ = f.read_double_attribute("/layers_reference", "t");
    if (ref_x_.size() != ref_id_.size() || ref_z_.size() != ref_id_.size())
      throw InputError("checkpoint: /layers_reference arrays differ in length");
    have_ref_ = true;
  }
}

}  // namespace granrt::dem
