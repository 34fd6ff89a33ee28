// Initial concentration field (see transport/initial_condition.hpp).
#include "granrt/continuum/transport/initial_condition.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "granrt/diagnostics/solid_volume_map.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/mixture.hpp"

namespace granrt::continuum {

namespace {
// Cell average over [z0, z1] of (1 + tanh((z - zi)/w))/2, exact: the antiderivative is
// (z + w log cosh((z - zi)/w))/2, written stably for large arguments.
double tanh_cell_average(double z0, double z1, double zi, double w) {
  auto F = [&](double z) {
    const double a = (z - zi) / w;
    const double logcosh = std::fabs(a) + std::log1p(std::exp(-2 * std::fabs(a))) - std::log(2.0);
    return 0.5 * (z + w * logcosh);
  };
  return (F(z1) - F(z0)) / (z1 - z0);
}

// Sum of the lateral modes m = 1..M, M = floor(4 W / H) (wavelengths >= H/4), each of unit
// amplitude with a seeded random phase, at the cell centres: mean-free, and the same modes and
// phases on every grid that resolves them (InputError naming continuum.nx otherwise).
std::vector<double> random_phase_modes(const diag::Grid& g, uint64_t seed) {
  const int M = static_cast<int>(std::floor(4.0 * g.W / g.H));
  if (2 * M + 2 > g.nx)
    throw InputError("initial.noise_kind = \"modes\" seeds the modes of wavelength >= H/4 (" + std::to_string(M) +
                     " of them in W = " + std::to_string(g.W / g.H) + " H): key 'continuum.nx' = " + std::to_string(g.nx) +
                     " resolves only " + std::to_string(g.nx / 2 - 1) + "; use at least " + std::to_string(2 * M + 2));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 2 * std::numbers::pi);
  std::vector<double> r(static_cast<std::size_t>(g.nx), 0.0);
  for (int m = 1; m <= M; ++m) {
    const double phase = U(rng);
    for (int i = 0; i < g.nx; ++i) r[static_cast<std::size_t>(i)] += std::cos(2 * std::numbers::pi * m * g.x(i) / g.W + phase);
  }
  return r;
}

// Seeded uniform numbers in [-1, 1] with their mean removed, one per entry, visited in order as
// visit(j, r_j): drawn twice (the mean first), so that no array of them is needed.
template <class Visit>
void for_each_mean_free_uniform(std::size_t n, uint64_t seed, Visit&& visit) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::mt19937_64 rng(seed);
  double mean = 0;
  for (std::size_t j = 0; j < n; ++j) mean += U(rng);
  mean /= static_cast<double>(n);
  rng.seed(seed);
  U.reset();
  for (std::size_t j = 0; j < n; ++j) visit(j, U(rng) - mean);
}

std::vector<double> mean_free_uniform(std::size_t n, uint64_t seed) {
  std::vector<double> r(n);
  for_each_mean_free_uniform(n, seed, [&](std::size_t j, double x) { r[j] = x; });
  return r;
}

// A block of whole columns of g: its grid, and where cell (i, k) of g is in it (npos: not there).
struct Block {
  diag::Grid grid;
  int first = 0;
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  Block(const diag::Grid& g, const ColumnBlock& own) : grid(g), first(own.first) {
    if (own.is_whole()) return;  // g itself (its W, not dx nx)
    grid.nx = own.columns;
    grid.W = g.dx() * own.columns;
  }
  bool holds(int i) const { return i >= first && i < first + grid.nx; }
  std::size_t at(int i, int k) const { return holds(i) ? grid.index(i - first, k) : npos; }
};

// Homogeneous start c0: c += noise r per cell, scaled per cell so that c stays in [0, 1]
// (amplitude noise * min(1, headroom / noise)); the residual mean is removed
// proportionally to the available headroom, so the amount of large grains is the case's.
// The sums over every cell of g, in its order; the block's cells kept.
void add_concentration_noise(diag::Field& f, const diag::Grid& g, const Block& block, double c0, double noise,
                             uint64_t seed) {
  const double step = std::min(noise, std::min(c0, 1.0 - c0));
  double added = 0, room_sum = 0;
  for_each_mean_free_uniform(g.size(), seed, [&](std::size_t j, double r) {
    const double d = r * step;
    const double v = c0 + d;
    added += d;
    room_sum += std::min(v, 1.0 - v);
    const std::size_t q = block.at(static_cast<int>(j % static_cast<std::size_t>(g.nx)), static_cast<int>(j / static_cast<std::size_t>(g.nx)));
    if (q != Block::npos) f.v[q] = v;
  });
  if (room_sum > 0 && added != 0) {
    // Remove the net change where there is room (keeps bounds: |added| << room_sum).
    for (auto& x : f.v) {
      const double room = std::min(x, 1.0 - x);
      x -= added * room / room_sum;
    }
  }
}

// The state of another run: its field snapshot (c, phi on the run's lab-frame grid) mapped by
// solid volume; the width comes from the run's data.h5 (/grid/x), which must match the case's.
InitialState state_from_snapshot(const Case& c, const diag::Grid& g) {
  namespace fs = std::filesystem;
  const std::string path = c.str("initial.fields_file");
  const std::string key = "initial.fields_file = '" + path + "'";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(key + ": no such file");
  const fs::path run_data = fs::path(path).parent_path().parent_path() / "data.h5";
  if (!fs::is_regular_file(run_data, ec))
    throw InputError(key + ": not a RUN/fields/NNNNNN.h5 snapshot (no " + run_data.string() + " beside it)");
  try {
    H5File snap(path, H5File::Mode::Read);
    for (const char* d : {"/c", "/phi"})
      if (!snap.exists(d)) throw InputError(key + ": the snapshot has no dataset " + std::string(d));
    std::vector<size_t> dims, dims_phi;
    const std::vector<double> cv = snap.read("/c", &dims), pv = snap.read("/phi", &dims_phi);
    if (dims.size() != 2 || dims != dims_phi) throw InputError(key + ": c and phi are not (nz x nx) fields of one grid");
    H5File run(run_data.string(), H5File::Mode::Read);
    const std::vector<double> xs = run.read("/grid/x"), zs = run.read("/grid/z");
    if (xs.size() != dims[1] || zs.size() != dims[0])
      throw InputError(key + ": its grid (" + std::to_string(dims[1]) + " x " + std::to_string(dims[0]) +
                       ") is not the grid of " + run_data.string());
    diag::Grid src;
    src.nx = static_cast<int>(dims[1]);
    src.nz = static_cast<int>(dims[0]);
    src.W = xs.size() > 1 ? (xs[1] - xs[0]) * static_cast<double>(xs.size()) : 2 * xs[0];
    src.H = zs.size() > 1 ? (zs[1] - zs[0]) * static_cast<double>(zs.size()) : 2 * zs[0];
    if (std::fabs(src.W - g.W) > 1e-6 * g.W)
      throw InputError(key + ": the run is " + std::to_string(src.W) + " m wide, the case " + std::to_string(g.W) +
                       " m (geometry.W)");
    // A continuum run's z is already the flow depth (its cells are not dilated): its cells are
    // carried by volume, not by the solids of its packing law phi(c).
    const bool flow_depth_grid = run.read_string_attribute("/", "solver") == "continuum";
    diag::Field cf(src), pf(src, 1.0);
    cf.v = cv;
    if (!flow_depth_grid) pf.v = pv;
    InitialState s;
    s.c = diag::map_by_solid_volume(cf, pf, g);
    s.t0 = snap.read_double_attribute("/", "time");
    if (!std::isfinite(s.t0) || s.t0 < 0) throw InputError(key + ": the snapshot's time is not a time");
    s.source = "the state of " + path + " at t = " + std::to_string(s.t0) + " s (" + std::to_string(src.nx) + " x " +
               std::to_string(src.nz) + " cells, large fraction of the solids " +
               std::to_string(diag::solid_large_fraction(cf, pf)) + ") mapped by " +
               (flow_depth_grid ? "cell volume (a continuum run)" : "solid volume");
    return s;
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw InputError(key + ": " + e.what());
  } catch (const std::exception& e) {
    throw InputError(key + ": cannot be read (" + std::string(e.what()) + ")");
  }
}

// Composition noise of a bed of finite grains (homogeneous start, initial.noise_kind = "grains").
// Grains of volumes v_s and v_l in independent (Poisson) numbers give the large fraction c of the
// solids in a solid volume V the variance
//     var c = c (1 - c) [(1 - c) v_l + c v_s] / V
// (delta c = ((1 - c) delta V_l - c delta V_s) / V, var V_x = v_x V_x). A continuum cell holds
// V = phi dx dz L, L = geometry.L the length along the flow its 2D state averages over. Drawn
// independently per cell this is white noise whose spectrum at resolved scales does not depend
// on the grid, e.g. the depth-averaged c_bar of mode k has the rms amplitude
// sqrt(2 var_cell dx dz / (H W)) (per cos or sin component) whatever dx, dz are. Uniform
// deviates of half-width sqrt(3 var). Where that does not fit in [0, 1] (fine grids), the noise is
// drawn on blocks of b x b cells, variance var_cell / b^2 each: the same spectrum at scales
// above the block. Mean-free, so the amount of large grains is the case's.
void add_grain_noise(diag::Field& f, const diag::Grid& g, const Block& block, const Case& c, double solid_fraction,
                     uint64_t seed) {
  const double c0 = c.real("initial.large_fraction");
  const double var_cell = grain_noise_strength(c, solid_fraction) / (g.dx() * g.dz());
  const double room = std::min(c0, 1 - c0);
  int b = 1;
  while (std::sqrt(3 * var_cell) / b > room) ++b;
  const int nbx = (g.nx + b - 1) / b, nbz = (g.nz + b - 1) / b;
  // The blocks are drawn row of blocks by row of blocks; once a row is drawn its cell rows are
  // made, so the residual mean (below) sums every cell of g in its order.
  std::vector<double> row(static_cast<std::size_t>(nbx));
  double m = 0;
  for_each_mean_free_uniform(static_cast<std::size_t>(nbx) * nbz, seed, [&](std::size_t q, double r) {
    const int bi = static_cast<int>(q % static_cast<std::size_t>(nbx)), bk = static_cast<int>(q / static_cast<std::size_t>(nbx));
    row[static_cast<std::size_t>(bi)] = r;
    if (bi != nbx - 1) return;
    for (int k = bk * b; k < std::min(g.nz, (bk + 1) * b); ++k)
      for (int i = 0; i < g.nx; ++i) {
        const int ci = i / b;
        const int cells = (std::min(g.nx, (ci + 1) * b) - ci * b) * (std::min(g.nz, (bk + 1) * b) - bk * b);
        const double a = std::min(room, std::sqrt(3 * var_cell / cells));
        const double x = c0 + a * row[static_cast<std::size_t>(ci)];
        m += x / static_cast<double>(g.size());
        const std::size_t j = block.at(i, k);
        if (j != Block::npos) f.v[j] = x;
      }
  });
  // Edge blocks of fewer cells break the exact mean-freeness; remove the residual.
  for (double& x : f.v) x = std::clamp(x - (m - c0), 0.0, 1.0);
}
}  // namespace

double grain_noise_strength(const Case& c, double solid_fraction) {
  if (!(solid_fraction > 0 && solid_fraction < 1))
    throw InputError("the grains' noise (initial.noise_kind or stability.seed = \"grains\") needs the bed's solid fraction "
                     "in (0, 1) (the calibration's packing), not " + std::to_string(solid_fraction));
  const Mixture m = Mixture::from_case(c);
  const double v_s = m.grain_volume_small(), v_l = m.grain_volume_large();
  const double L = c.length_m("geometry.L");
  const double c0 = c.real("initial.large_fraction");
  return c0 * (1 - c0) * ((1 - c0) * v_l + c0 * v_s) / (solid_fraction * L);
}

double grain_noise_mode_amplitude(const Case& c, double solid_fraction) {
  return std::sqrt(2 * grain_noise_strength(c, solid_fraction) / (c.length_m("geometry.W") * c.length_m("geometry.H")));
}

InitialState initial_state(const Case& c, const diag::Grid& g, double solid_fraction) {
  return initial_state(c, g, solid_fraction, ColumnBlock::whole(g.nz, g.nx));
}

InitialState initial_state(const Case& c, const diag::Grid& g, double solid_fraction, const ColumnBlock& own) {
  if (own.rows != g.nz || own.nx != g.nx || own.first < 0 || own.columns < 1 || own.first + own.columns > g.nx)
    throw std::logic_error("initial_state: the block is not a block of whole columns of the grid");
  const Block block(g, own);
  if (c.str("initial.kind") == "fields") {
    // The snapshot is mapped onto the whole grid (its cells overlap the block's edges), then cut.
    InitialState s = state_from_snapshot(c, g);
    if (own.is_whole()) return s;
    diag::Field part(block.grid);
    for (int k = 0; k < g.nz; ++k)
      for (int i = own.first; i < own.first + own.columns; ++i) part.v[block.at(i, k)] = s.c(i, k);
    s.c = std::move(part);
    return s;
  }
  InitialState s;
  s.c = diag::Field(block.grid);
  const double H = g.H;
  const double unit = c.length_unit_m();
  const double noise = c.real("initial.noise");
  const auto seed = static_cast<uint64_t>(c.integer("initial.seed"));
  diag::Field& f = s.c;
  if (c.str("initial.kind") == "homogeneous") {
    const double c0 = c.real("initial.large_fraction");
    std::fill(f.v.begin(), f.v.end(), c0);
    if (c.str("initial.noise_kind") == "grains") add_grain_noise(f, g, block, c, solid_fraction, seed);
    else if (noise > 0) add_concentration_noise(f, g, block, c0, noise, seed);
  } else {
    // Two layers: the noise displaces the interface (a c-noise would be clipped away where
    // c = 0 or 1 and leave the sharp interface unperturbed). Column i's interface moves by
    // noise H r_i: "uniform", r_i mean-free uniform in [-1, 1], gives the depth average c_bar(x)
    // a lateral rms noise / sqrt(3), the seed the linear stability's noise_amplitude stands for;
    // "modes", r_i the sum of the random-phase modes of wavelength >= H/4, gives each of them
    // the amplitude noise in c_bar = 1 - z_i/H on any grid. The amount of large grains is
    // unchanged either way (c_bar is linear in z_i).
    const double h0 = c.real("initial.interface_height");
    const double amp = c.real("initial.perturbation_amplitude");
    const double lam = c.real("initial.perturbation_wavelength") * unit;
    const double w = c.real("initial.smoothing_width") * unit;
    const auto r = noise <= 0 ? std::vector<double>(static_cast<std::size_t>(g.nx), 0.0)
                   : c.str("initial.noise_kind") == "modes" ? random_phase_modes(g, seed)
                                                            : mean_free_uniform(static_cast<std::size_t>(g.nx), seed);
    for (int i = own.first; i < own.first + own.columns; ++i) {
      const double x = g.x(i);
      const double zi = H * (h0 + (lam > 0 ? amp * std::cos(2 * std::numbers::pi * x / lam) : 0.0) +
                             noise * r[static_cast<std::size_t>(i)]);
      for (int k = 0; k < g.nz; ++k) {
        const double z0 = k * g.dz(), z1 = z0 + g.dz();
        // Sharp interface: the cell's volume fraction above z_i.
        f.v[block.at(i, k)] = w > 0 ? tanh_cell_average(z0, z1, zi, w) : std::clamp((z1 - std::max(z0, zi)) / g.dz(), 0.0, 1.0);
      }
    }
  }
  s.source = c.str("initial.kind") + " (seed " + std::to_string(c.integer("initial.seed")) + ", noise " +
             (c.str("initial.noise_kind") == "grains" ? std::string("of the grains")
              : c.str("initial.noise_kind") == "modes" ? std::to_string(c.real("initial.noise")) + " in every mode of wavelength >= H/4"
                                                         : std::to_string(c.real("initial.noise"))) +
             ")";
  return s;
}

diag::Field initial_concentration(const Case& c, const diag::Grid& g, double solid_fraction) {
  return initial_state(c, g, solid_fraction).c;
}

}  // namespace granrt::continuum
