// Bands of the depth-averaged concentration and their tracking over time (definitions in bands.hpp).
#include "granrt/diagnostics/bands.hpp"
#include "granrt/diagnostics/field.hpp"  // periodic_column

#include <algorithm>
#include <cmath>
#include <limits>

namespace granrt::diag {

namespace {

double wrap_x(double x, double W) {
  x = std::fmod(x, W);
  if (x < 0) x += W;
  if (x >= W) x -= W;
  return x;
}

}  // namespace

double periodic_distance(double a, double b, double W) {
  const double d = std::fabs(wrap_x(a, W) - wrap_x(b, W));
  return std::min(d, W - d);
}

std::vector<Band> find_bands(const std::vector<double>& c_bar, double W, const BandOptions& opt) {
  const int n = static_cast<int>(c_bar.size());
  std::vector<Band> out;
  if (n < 2) return out;
  double mean = 0;
  for (double c : c_bar) mean += c;
  mean /= n;
  std::vector<double> d(c_bar.size());
  double dmax = 0;
  for (int i = 0; i < n; ++i) {
    d[static_cast<size_t>(i)] = c_bar[static_cast<size_t>(i)] - mean;
    dmax = std::max(dmax, std::fabs(d[static_cast<size_t>(i)]));
  }
  if (!(dmax > opt.absolute_floor) || !(dmax > opt.noise_floor)) return out;
  const double dx = W / n;

  auto label = [&](double thr) {
    std::vector<int> s(static_cast<size_t>(n), 0);
    for (int i = 0; i < n; ++i) {
      const double v = d[static_cast<size_t>(i)];
      s[static_cast<size_t>(i)] = v > thr ? 1 : (v < -thr ? -1 : 0);
    }
    return s;
  };
  const bool noise_sets_threshold = opt.noise_floor > opt.neutral_fraction * dmax;
  std::vector<int> s = label(std::max(opt.neutral_fraction * dmax, opt.noise_floor));
  // Only one sign above the threshold (a narrow peak over a broad shallow dip): the neutral cells
  // are the other band; label by the plain sign of d, unless that sign is noise.
  {
    int pos = 0, neg = 0;
    for (int v : s) {
      pos += v > 0;
      neg += v < 0;
    }
    if (!(pos && neg)) {
      if (!noise_sets_threshold) {
        s = label(0.0);
      } else {
        const int other = pos ? -1 : 1;
        for (int& v : s)
          if (v == 0) v = other;
      }
    }
  }
  std::vector<int> labelled;
  for (int i = 0; i < n; ++i)
    if (s[static_cast<size_t>(i)] != 0) labelled.push_back(i);
  const int m = static_cast<int>(labelled.size());
  // Start at a labelled cell whose labelled predecessor has the other sign (exists: both signs occur).
  int start = -1;
  for (int a = 0; a < m; ++a)
    if (s[static_cast<size_t>(labelled[static_cast<size_t>(a)])] !=
        s[static_cast<size_t>(labelled[static_cast<size_t>(periodic_column(a - 1, m))])]) {
      start = a;
      break;
    }
  if (start < 0) return out;

  // Runs of labelled cells of one sign, in cyclic order from `start`, in unwrapped cell indices.
  struct Run {
    int sense, first, last;  // unwrapped cell indices, first <= last
  };
  std::vector<Run> runs;
  int prev_unwrapped = -1;
  for (int q = 0; q < m; ++q) {
    const int cell = labelled[static_cast<size_t>((start + q) % m)];
    int u = cell;
    while (u <= prev_unwrapped) u += n;
    prev_unwrapped = u;
    const int sense = s[static_cast<size_t>(cell)];
    if (runs.empty() || runs.back().sense != sense) runs.push_back({sense, u, u});
    else runs.back().last = u;
  }
  // Boundary after run r: the zero crossing of d in the gap up to the next run (unwrapped x).
  const size_t nr = runs.size();
  std::vector<double> boundary(nr);
  for (size_t r = 0; r < nr; ++r) {
    const int a = runs[r].last;
    int b = runs[(r + 1) % nr].first;
    while (b <= a) b += n;
    const double mid = 0.5 * (a + b + 1) * dx;  // middle of the gap between the two cell centres
    double best = mid, best_dist = std::numeric_limits<double>::infinity();
    for (int j = a; j < b; ++j) {
      const double d0 = d[static_cast<size_t>(periodic_column(j, n))], d1 = d[static_cast<size_t>(periodic_column(j + 1, n))];
      double x = 0;
      if (d0 == 0) x = (j + 0.5) * dx;
      else if (d0 * d1 < 0) x = (j + 0.5 + d0 / (d0 - d1)) * dx;
      else continue;
      if (std::fabs(x - mid) < best_dist) {
        best_dist = std::fabs(x - mid);
        best = x;
      }
    }
    boundary[r] = best;
  }
  for (size_t r = 0; r < nr; ++r) {
    double lo = boundary[(r + nr - 1) % nr], hi = boundary[r];
    while (hi <= lo) hi += W;
    Band b;
    b.sense = runs[r].sense;
    b.width_m = hi - lo;
    b.centre_m = wrap_x(0.5 * (lo + hi), W);
    for (int j = runs[r].first; j <= runs[r].last; ++j) {
      const double v = std::fabs(d[static_cast<size_t>(periodic_column(j, n))]);
      if (v > b.amplitude) {
        b.amplitude = v;
        b.peak_m = (periodic_column(j, n) + 0.5) * dx;
      }
    }
    out.push_back(b);
  }
  std::sort(out.begin(), out.end(), [](const Band& x, const Band& y) { return x.centre_m < y.centre_m; });
  return out;
}

std::vector<Band> large_rich_bands(const std::vector<double>& c_bar, double W, const BandOptions& opt) {
  std::vector<Band> all = find_bands(c_bar, W, opt), out;
  for (const auto& b : all)
    if (b.sense > 0) out.push_back(b);
  return out;
}

double band_wavelength(const std::vector<Band>& large_rich, double W) {
  return large_rich.empty() ? 0.0 : W / static_cast<double>(large_rich.size());
}

void BandTracker::add(double t, const std::vector<double>& c_bar, std::optional<double> si) {
  add_bands(t, large_rich_bands(c_bar, W_, opt_), si);
}

void BandTracker::add_bands(double t, std::vector<Band> now, std::optional<double> si) {
  std::vector<int> ids(now.size(), -1);
  if (t_.empty()) {
    for (auto& id : ids) id = next_id_++;
  } else {
    // Each previous band continues into its nearest overlapping new band.
    std::vector<std::vector<size_t>> pred(now.size());
    for (size_t p = 0; p < bands_.size(); ++p) {
      size_t best = now.size();
      double best_d = std::numeric_limits<double>::infinity();
      for (size_t q = 0; q < now.size(); ++q) {
        const double dist = periodic_distance(bands_[p].centre_m, now[q].centre_m, W_);
        if (dist <= 0.5 * (bands_[p].width_m + now[q].width_m) && dist < best_d) {
          best_d = dist;
          best = q;
        }
      }
      if (best < now.size()) pred[best].push_back(p);
      else ++deaths_;
    }
    for (size_t q = 0; q < now.size(); ++q) {
      if (pred[q].empty()) {
        ids[q] = next_id_++;
        ++births_;
        continue;
      }
      size_t nearest = pred[q].front();
      for (size_t p : pred[q])
        if (periodic_distance(bands_[p].centre_m, now[q].centre_m, W_) <
            periodic_distance(bands_[nearest].centre_m, now[q].centre_m, W_))
          nearest = p;
      ids[q] = ids_[nearest];
      if (pred[q].size() >= 2) {
        MergeEvent e;
        e.time_s = t;
        e.previous_time_s = t_.back();
        for (size_t p : pred[q]) e.merged_ids.push_back(ids_[p]);
        std::sort(e.merged_ids.begin(), e.merged_ids.end());
        e.id = ids[q];
        e.count_before = static_cast<int>(bands_.size());
        e.count_after = static_cast<int>(now.size());
        e.si_before = si_;
        e.si_after = si;
        merges_.push_back(e);
      }
    }
  }
  t_.push_back(t);
  for (size_t q = 0; q < now.size(); ++q) tracks_.push_back({t, ids[q], now[q]});
  counts_.push_back(static_cast<int>(now.size()));
  lambda_.push_back(band_wavelength(now, W_));
  bands_ = std::move(now);
  ids_ = std::move(ids);
  si_ = si;
}

}  // namespace granrt::diag
