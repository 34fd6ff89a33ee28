// Frozen-time base profiles on the Chebyshev grid and their linear response (see frozen_profiles.hpp).
#include "granrt/continuum/stability/frozen_profiles.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "granrt/diagnostics/segregation.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum::stability {

namespace {

struct Pchip {
  std::vector<double> x, y, d;
  size_t interval(double q) const {
    if (q <= x.front()) return 0;
    if (q >= x.back()) return x.size() - 2;
    return static_cast<size_t>(std::upper_bound(x.begin(), x.end(), q) - x.begin()) - 1;
  }
  double value(double q) const {
    const size_t i = interval(q);
    const double h = x[i + 1] - x[i], s = (std::clamp(q, x.front(), x.back()) - x[i]) / h;
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s), h01 = s * s * (3 - 2 * s),
                 h11 = s * s * (s - 1);
    return h00 * y[i] + h10 * h * d[i] + h01 * y[i + 1] + h11 * h * d[i + 1];
  }
  double slope(double q) const {
    if (q < x.front() || q > x.back()) return 0.0;
    const size_t i = interval(q);
    const double h = x[i + 1] - x[i], s = (q - x[i]) / h;
    const double d00 = 6 * s * (s - 1) / h, d10 = (1 - s) * (1 - 3 * s), d01 = -6 * s * (s - 1) / h,
                 d11 = s * (3 * s - 2);
    return d00 * y[i] + d10 * d[i] + d01 * y[i + 1] + d11 * d[i + 1];
  }
};

/// Cubic Lagrange weights on sorted points x for query q (4-point stencil, clamped at the ends).
void cubic_weights(const std::vector<double>& x, double q, size_t& start, double w[4]) {
  const size_t m = x.size();
  size_t i = static_cast<size_t>(std::upper_bound(x.begin(), x.end(), q) - x.begin());
  i = i == 0 ? 0 : i - 1;
  start = i == 0 ? 0 : std::min(i - 1, m - 4);
  for (int a = 0; a < 4; ++a) {
    double l = 1;
    for (int b = 0; b < 4; ++b)
      if (a != b) l *= (q - x[start + b]) / (x[start + a] - x[start + b]);
    w[a] = l;
  }
}

/// Matrix (nodes x points) of cubic Lagrange interpolation from points x to the nodes z.
Eigen::MatrixXd cubic_matrix(const std::vector<double>& x, const Eigen::VectorXd& z) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(z.size(), static_cast<Eigen::Index>(x.size()));
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    size_t s;
    double w[4];
    cubic_weights(x, z(j), s, w);
    for (int a = 0; a < 4; ++a) M(j, static_cast<Eigen::Index>(s) + a) = w[a];
  }
  return M;
}

Eigen::VectorXd cubic_interp(const std::vector<double>& x, const std::vector<double>& f, const Eigen::VectorXd& z) {
  Eigen::VectorXd out(z.size());
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    size_t s;
    double w[4];
    cubic_weights(x, z(j), s, w);
    out(j) = 0;
    for (int a = 0; a < 4; ++a) out(j) += w[a] * f[s + static_cast<size_t>(a)];
  }
  return out;
}

/// The Chebyshev grid for a profile: sinh-clustered at the steepest front when it is thin.
ChebyshevGrid grid_for(const ColumnProfile& prof, double H, const FreezeOptions& opt) {
  if (!opt.cluster) return ChebyshevGrid(opt.n_cheb, H);
  const int ns = 4000;
  double cmin = 1e300, cmax = -1e300, gmax = 0, zmax = 0;
  int imax = 0;
  for (int i = 0; i <= ns; ++i) {
    const double z = H * i / ns, c = prof.c(z), g = std::abs(prof.dcdz(z));
    cmin = std::min(cmin, c);
    cmax = std::max(cmax, c);
    if (g > gmax) {
      gmax = g;
      zmax = z;
      imax = i;
    }
  }
  // Golden-section refinement of the steepest point between the neighbouring samples.
  double a = H * std::max(imax - 1, 0) / ns, b = H * std::min(imax + 1, ns) / ns;
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 40; ++it) {
    const double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
    if (std::abs(prof.dcdz(x1)) > std::abs(prof.dcdz(x2))) b = x2; else a = x1;
  }
  const double zr = 0.5 * (a + b), gr_max = std::abs(prof.dcdz(zr));
  if (gr_max > gmax) {
    gmax = gr_max;
    zmax = zr;
  }
  const double dc = cmax - cmin;
  if (!(gmax > 0) || dc < 1e-6) return ChebyshevGrid(opt.n_cheb, H);
  const double width = dc / gmax;  // 2 delta for a tanh front of width delta
  if (width >= H / 8) return ChebyshevGrid(opt.n_cheb, H);
  return ChebyshevGrid(opt.n_cheb, H, zmax, 0.5 * width);
}

}  // namespace

ColumnProfile profile_from_cells(const diag::Grid& g, const std::vector<double>& c) {
  auto p = std::make_shared<Pchip>();
  const int nz = g.nz;
  p->x.push_back(0.0);
  p->y.push_back(c.front());
  for (int k = 0; k < nz; ++k) {
    p->x.push_back(g.z(k));
    p->y.push_back(c[static_cast<size_t>(k)]);
  }
  p->x.push_back(g.H);
  p->y.push_back(c.back());
  const size_t m = p->x.size();
  std::vector<double> h(m - 1), del(m - 1);
  for (size_t i = 0; i + 1 < m; ++i) {
    h[i] = p->x[i + 1] - p->x[i];
    del[i] = (p->y[i + 1] - p->y[i]) / h[i];
  }
  p->d.assign(m, 0.0);  // zero slope at the walls (mirror ghosts)
  for (size_t i = 1; i + 1 < m; ++i) {
    if (del[i - 1] * del[i] <= 0) continue;
    const double w1 = 2 * h[i] + h[i - 1], w2 = h[i] + 2 * h[i - 1];
    p->d[i] = (w1 + w2) / (w1 / del[i - 1] + w2 / del[i]);
  }
  return {[p](double z) { return p->value(z); }, [p](double z) { return p->slope(z); }};
}

FrozenProfiles freeze_profiles(const ColumnModel& model, const ColumnProfile& profile, double t,
                               const FreezeOptions& opt, const std::vector<double>* cells) {
  const double H = model.H;
  FrozenProfiles f;
  f.t = t;
  f.grid = grid_for(profile, H, opt);
  f.g_z = -model.material.g_normal();
  f.bottom = model.bottom;
  f.top = model.top;
  f.segregation = model.switches.segregation;
  f.diffusion = model.switches.diffusion;
  const Eigen::Index n = f.grid.points();
  const Eigen::VectorXd& z = f.grid.z();
  for (auto* v : {&f.c, &f.dcdz, &f.rho, &f.drho_dc, &f.eta, &f.gammadot, &f.p, &f.ws, &f.dws_dc, &f.dws_dgd,
                  &f.dws_dp, &f.Dz, &f.dDz_dc, &f.dDz_dgd, &f.Dx})
    v->setZero(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    f.c(j) = std::clamp(profile.c(z(j)), 0.0, 1.0);
    f.dcdz(j) = profile.dcdz(z(j));
    f.rho(j) = model.bulk_density(f.c(j));
    f.drho_dc(j) = model.bulk_density_dc(f.c(j));
    f.eta(j) = model.viscosity_value;
  }
  f.G.setZero(n, n);
  f.P.setZero(n, n);
  if (!model.needs_base_flow()) {
    if (model.switches.diffusion) {
      f.Dz.setConstant(*model.switches.diffusivity_value);
      f.Dx.setConstant(*model.switches.diffusivity_value);
    }
    return f;
  }

  // Base flow on a uniform column.
  std::vector<double> cb;
  int nz = opt.flow_nz;
  if (cells) {
    cb = *cells;
    nz = static_cast<int>(cb.size());
  } else {
    cb.resize(static_cast<size_t>(nz));
    for (int k = 0; k < nz; ++k) cb[static_cast<size_t>(k)] = std::clamp(profile.c((k + 0.5) * H / nz), 0.0, 1.0);
  }
  const auto flow = model.base_flow(nz);
  BaseFlowState s0;
  flow->compute(cb, s0);
  std::vector<double> zf(static_cast<size_t>(nz) + 1), zc(static_cast<size_t>(nz));
  for (int k = 0; k <= nz; ++k) zf[static_cast<size_t>(k)] = H * k / nz;
  for (int k = 0; k < nz; ++k) zc[static_cast<size_t>(k)] = (k + 0.5) * H / nz;
  f.p = cubic_interp(zf, s0.p_face, z).cwiseMax(0.0);
  f.gammadot = cubic_interp(zf, s0.gammadot_face, z).cwiseMax(0.0);
  if (model.viscosity_mu_I) f.eta = model.calibration.viscosity.factor * cubic_interp(zc, s0.eta, z);
  for (Eigen::Index j = 0; j < n; ++j)
    if (!(f.eta(j) > 0) || !std::isfinite(f.eta(j)))
      throw RunError("stability: non-positive or non-finite base viscosity at z = " + std::to_string(z(j)) + " m");

  const Material& m = model.material;
  const SegregationVelocity& seg = model.calibration.segregation;
  // The column's SI, weighted by the base flow's solid fraction as the continuum weights it.
  auto column_si = [&](const std::vector<double>& cells_c, const BaseFlowState& st) {
    diag::Field cf(diag::Grid{1, nz, 1.0, H}), ph(cf.grid);
    cf.v = cells_c;
    ph.v = st.phi;
    return diag::segregation_index(cf, &ph);
  };
  const bool column_term = model.switches.segregation && seg.has_column_term();
  f.si = column_si(cb, s0);
  const double ws_column = column_term ? seg.column_drift(f.si, m) : 0.0;
  if (column_term) f.dws_dsi = seg.dcolumn_drift_dsi(f.si, m);
  const Diffusivity& dif = model.calibration.diffusivity;
  const double gd_scale = std::max(f.gammadot.maxCoeff(), 1e-30), p_scale = std::max(f.p.maxCoeff(), 1e-30);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double c = f.c(j), gd = f.gammadot(j), p = f.p(j);
    if (model.switches.segregation) {
      f.ws(j) = seg.w_s(c, gd, p, m) + ws_column + seg.wall_drift(z(j), m);  // the wall term is fixed in z
      f.dws_dc(j) = seg.dws_dc(c, gd, p, m);
      const double hg = 1e-3 * gd_scale, hp = 1e-4 * p_scale;
      f.dws_dgd(j) = (seg.w_s(c, gd + hg, p, m) - seg.w_s(c, gd - hg, p, m)) / (2 * hg);
      f.dws_dp(j) = (seg.w_s(c, gd, p + hp, m) - seg.w_s(c, gd, p - hp, m)) / (2 * hp);
    }
    if (model.switches.diffusion) {
      if (model.switches.diffusivity_value) {
        f.Dz(j) = f.Dx(j) = *model.switches.diffusivity_value;
      } else {
        f.Dz(j) = dif.D_z(c, gd, m);
        f.Dx(j) = dif.D_x(c, gd, m);
        const double hg = 1e-3 * gd_scale;
        f.dDz_dc(j) = dif.dDz_dc(c, gd, m);
        f.dDz_dgd(j) = (dif.D_z(c, gd + hg, m) - dif.D_z(c, gd - hg, m)) / (2 * hg);  // linear in gammadot
      }
    }
  }

  const bool need_response = model.switches.segregation || (model.switches.diffusion && !model.switches.diffusivity_value);
  if (!need_response) return f;
  // Finite-difference Jacobian of the discrete base flow with respect to each cell.
  Eigen::MatrixXd Jg(nz + 1, nz), Jp(nz + 1, nz);
  Eigen::RowVectorXd Jsi = Eigen::RowVectorXd::Zero(nz);
  BaseFlowState s1;
  std::vector<double> cp = cb;
  for (int k = 0; k < nz; ++k) {
    const size_t kk = static_cast<size_t>(k);
    const double dc = cb[kk] > 0.5 ? -1e-7 : 1e-7;
    cp[kk] = cb[kk] + dc;
    flow->compute(cp, s1);
    cp[kk] = cb[kk];
    for (int q = 0; q <= nz; ++q) {
      const size_t qq = static_cast<size_t>(q);
      Jg(q, k) = (s1.gammadot_face[qq] - s0.gammadot_face[qq]) / dc;
      Jp(q, k) = (s1.p_face[qq] - s0.p_face[qq]) / dc;
    }
    if (column_term) {
      cp[kk] = cb[kk] + dc;
      Jsi(k) = (column_si(cp, s1) - f.si) / dc;
      cp[kk] = cb[kk];
    }
  }
  const Eigen::MatrixXd to_cells = f.grid.interpolation(zc);  // nz x n
  const Eigen::MatrixXd from_faces = cubic_matrix(zf, z);      // n x (nz + 1)
  f.G = from_faces * (Jg * to_cells);
  f.P = from_faces * (Jp * to_cells);
  if (column_term) f.S = Jsi * to_cells;
  return f;
}

}  // namespace granrt::continuum::stability
