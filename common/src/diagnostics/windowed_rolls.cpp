// Rolls of the window-averaged transverse flow with a noise rule (definitions in windowed_rolls.hpp).
#include "granrt/diagnostics/windowed_rolls.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granrt::diag {

double WindowedRollReport::max_strength_noise_m2_s() const {
  double best = 0, noise = 0;
  for (size_t j = 0; j < rolls.rolls.size(); ++j)
    if (std::fabs(rolls.rolls[j].strength_m2_s) > best) {
      best = std::fabs(rolls.rolls[j].strength_m2_s);
      noise = roll_noise_m2_s[j];
    }
  return noise;
}

int WindowedRollReport::strongest_candidate() const {
  int best = -1;
  for (size_t j = 0; j < candidates.size(); ++j)
    if (best < 0 || std::fabs(candidates[j].strength_m2_s) > std::fabs(candidates[static_cast<size_t>(best)].strength_m2_s))
      best = static_cast<int>(j);
  return best;
}

double psi_noise_at(const WindowedRollReport& r, double z_m) {
  const Grid& g = r.psi_mean.grid;
  if (r.psi_noise_m2_s.empty() || g.nz <= 0) return 0.0;
  const int k = std::clamp(static_cast<int>(std::floor(z_m / g.dz())), 0, g.nz - 1);
  return r.psi_noise_m2_s[static_cast<size_t>(k)];
}

WindowedRollReport windowed_rolls(const std::vector<double>& times_s, const std::vector<const Field*>& u,
                                  const std::vector<const Field*>& w, double t_s, const WindowedRollOptions& opt) {
  if (u.size() != times_s.size() || w.size() != times_s.size())
    throw std::invalid_argument("windowed_rolls: one u and one w per snapshot time");
  WindowedRollReport rep;
  rep.window = select_window(times_s, t_s, opt.window.width_s);
  rep.snapshots = static_cast<int>(rep.window.members.size());
  if (rep.window.empty()) return rep;
  const Grid g = u[rep.window.members.front()]->grid;
  std::vector<const std::vector<double>*> us, ws, psis;
  std::vector<Field> psi_j;
  psi_j.reserve(rep.window.members.size());
  for (size_t j : rep.window.members) {
    const Grid& a = u[j]->grid;
    if (a.nx != g.nx || a.nz != g.nz || a.W != g.W || a.H != g.H)
      throw std::invalid_argument("windowed_rolls: snapshots on different grids");
    us.push_back(&u[j]->v);
    ws.push_back(&w[j]->v);
    psi_j.push_back(streamfunction(*u[j], *w[j]).psi);
  }
  for (const auto& p : psi_j) psis.push_back(&p.v);
  const SampleMean mu = sample_mean(us), mw = sample_mean(ws), mp = sample_mean(psis);
  rep.u_mean = Field(g);
  rep.w_mean = Field(g);
  rep.psi_standard_error = Field(g);
  rep.u_mean.v = mu.mean;
  rep.w_mean.v = mw.mean;
  rep.psi_standard_error.v = mp.standard_error;
  double se2 = 0, sp2 = 0;
  for (size_t c = 0; c < g.size(); ++c) {
    se2 += mu.standard_error[c] * mu.standard_error[c] + mw.standard_error[c] * mw.standard_error[c];
    sp2 += mu.mean[c] * mu.mean[c] + mw.mean[c] * mw.mean[c];
  }
  rep.flow_standard_error_m_s = std::sqrt(se2 / static_cast<double>(g.size()));
  rep.flow_rms_m_s = std::sqrt(sp2 / static_cast<double>(g.size()));
  rep.psi_noise_m2_s.assign(static_cast<size_t>(g.nz), 0.0);
  for (int k = 0; k < g.nz; ++k) {
    double s = 0;
    for (int i = 0; i < g.nx; ++i) s += rep.psi_standard_error(i, k) * rep.psi_standard_error(i, k);
    rep.psi_noise_m2_s[static_cast<size_t>(k)] = std::sqrt(s / g.nx);
  }
  rep.noise_known = rep.snapshots >= std::max(2, opt.window.min_snapshots);

  const RollReport all = find_rolls(rep.u_mean, rep.w_mean, opt.rolls);
  rep.psi_mean = streamfunction(rep.u_mean, rep.w_mean).psi;
  rep.candidates = all.rolls;
  for (const auto& r : all.rolls) rep.candidate_noise_m2_s.push_back(psi_noise_at(rep, r.z_centre_m));
  rep.rolls.residual = all.residual;
  if (!rep.noise_known) return rep;
  std::vector<Roll> kept;
  for (size_t j = 0; j < all.rolls.size(); ++j)
    if (std::fabs(all.rolls[j].strength_m2_s) > opt.window.noise_factor * rep.candidate_noise_m2_s[j])
      kept.push_back(all.rolls[j]);
  rep.rolls = roll_report(std::move(kept), all.residual);
  for (const auto& r : rep.rolls.rolls) rep.roll_noise_m2_s.push_back(psi_noise_at(rep, r.z_centre_m));
  return rep;
}

}  // namespace granrt::diag
