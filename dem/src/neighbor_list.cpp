// Cell list + Verlet list (half list with skin). Listing criterion for a pair
// (i < j, i moving): |r_i - r_j + shift| < r_i + r_j + skin (m), with the periodic
// image found from the neighbour cell's wrap in x and y.
#include "granrt/dem/neighbor_list.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "avx512.hpp"

#include "granrt/dem/contact_forces.hpp"
#include "granrt/dem/species.hpp"
#include "granrt/errors.hpp"

namespace granrt::dem {

void NeighborList::bin(const Particles& p, const PeriodicBox& box, double min_cell, CellGrid& g) {
  const std::size_t n = p.size();
  g.nx = static_cast<int>(std::floor(box.W / min_cell));
  g.ny = static_cast<int>(std::floor(box.L / min_cell));
  if (g.nx < 3 || g.ny < 3) {
    std::ostringstream m;
    m << "neighbour list: the box (W = " << box.W << " m, L = " << box.L
      << " m) holds fewer than 3 cells of the cutoff width " << min_cell << " m";
    throw RunError(m.str());
  }
  g.wx = box.W / g.nx;
  g.wy = box.L / g.ny;
  double zlo = 0, zhi = 0;
  if (n > 0) {
    zlo = *std::min_element(p.z.begin(), p.z.end());
    zhi = *std::max_element(p.z.begin(), p.z.end());
  }
  g.wz = min_cell;
  g.z_min = zlo;
  const double nzd = std::floor((zhi - zlo) / g.wz) + 1.0;
  if (!(nzd < 1e7) || !(nzd * g.nx * g.ny < 2e8))
    throw RunError("neighbour list: particles span too tall a column to bin (z from " + std::to_string(zlo) + " to " +
                   std::to_string(zhi) + " m)");
  g.nz = static_cast<int>(nzd);
  const std::size_t nc = g.cells();
  g.start.assign(nc + 1, 0);
  g.cell_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    int cx = std::clamp(static_cast<int>(std::floor(p.x[i] / g.wx)), 0, g.nx - 1);
    int cy = std::clamp(static_cast<int>(std::floor(p.y[i] / g.wy)), 0, g.ny - 1);
    int cz = std::clamp(static_cast<int>(std::floor((p.z[i] - g.z_min) / g.wz)), 0, g.nz - 1);
    const std::int32_t c = cx + g.nx * (cy + g.ny * cz);
    g.cell_of[i] = c;
    ++g.start[c + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) g.start[c + 1] += g.start[c];
  g.items.resize(n);
  std::vector<std::int32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) g.items[fill[g.cell_of[i]]++] = static_cast<std::int32_t>(i);
}

namespace {
std::uint64_t next_generation() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

#if GRANRT_DEM_AVX512
// The candidates of one particle i in one cell, eight at a time: the same test as the
// scalar loop (j > i and |r_i - r_j + shift|^2 < (R_i + R_j + skin)^2, same operation
// order) on the cell's particles in item order, from cell-ordered copies of x, y, z, R.
// Appends the accepted j to out (item order) and returns the new count.
__attribute__((target("avx512f,avx512vl,avx512dq"))) std::size_t scan_cell(
    std::int32_t i, double xi, double yi, double zi, double ri, double shx, double shy, double skin,
    const std::int32_t* items, const double* bx, const double* by, const double* bz, const double* br,
    std::int32_t q0, std::int32_t q1, std::int32_t* out, std::size_t m) {
  const __m512d vx = _mm512_set1_pd(xi), vy = _mm512_set1_pd(yi), vz = _mm512_set1_pd(zi), vr = _mm512_set1_pd(ri);
  const __m512d sx = _mm512_set1_pd(shx), sy = _mm512_set1_pd(shy), sk = _mm512_set1_pd(skin);
  const __m256i vi = _mm256_set1_epi32(i);
  for (std::int32_t q = q0; q < q1; q += 8) {
    const std::int32_t left = q1 - q;
    const __mmask8 lm = left >= 8 ? static_cast<__mmask8>(0xff) : static_cast<__mmask8>((1u << left) - 1u);
    const __m256i vj = _mm256_maskz_loadu_epi32(lm, items + q);
    const __m512d dx = _mm512_add_pd(_mm512_sub_pd(vx, _mm512_maskz_loadu_pd(lm, bx + q)), sx);
    const __m512d dy = _mm512_add_pd(_mm512_sub_pd(vy, _mm512_maskz_loadu_pd(lm, by + q)), sy);
    const __m512d dz = _mm512_sub_pd(vz, _mm512_maskz_loadu_pd(lm, bz + q));
    const __m512d cut = _mm512_add_pd(_mm512_add_pd(vr, _mm512_maskz_loadu_pd(lm, br + q)), sk);
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const __mmask8 ok = static_cast<__mmask8>(_mm512_mask_cmp_pd_mask(lm, d2, _mm512_mul_pd(cut, cut), _CMP_LT_OQ) &
                                              _mm256_cmpgt_epi32_mask(vj, vi));
    if (ok == 0) continue;
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + m), _mm256_maskz_compress_epi32(ok, vj));
    m += static_cast<std::size_t>(__builtin_popcount(ok));
  }
  return m;
}
#endif
}  // namespace

void NeighborList::build(const Particles& p, const PeriodicBox& box, double skin, double min_cell, int threads) {
  bin(p, box, min_cell, grid_);
  const CellGrid& g = grid_;
  const std::size_t nm = p.n_moving, n = p.size();
  const auto sx = box.shift_x(), sy = box.shift_y();
  const double* X = p.x.data();
  const double* Y = p.y.data();
  const double* Z = p.z.data();
  const double* R = p.radius.data();

  int nt = 1;
#ifdef _OPENMP
  nt = threads > 0 ? threads : omp_get_max_threads();
#endif
  (void)threads;
  std::vector<std::vector<std::int32_t>> loc_first(nt), loc_second(nt);
  std::vector<std::vector<std::uint8_t>> loc_code(nt);
  std::vector<std::size_t> chunk_begin(nt + 1, 0);
  for (int t = 0; t <= nt; ++t) chunk_begin[t] = nm * static_cast<std::size_t>(t) / nt;

  // Cell-ordered copies of the positions and radii (the vector scan loads them contiguously).
  const bool vec = ContactForces::vector_kernel();
  std::vector<double> bx, by, bz, br;
  if (vec) {
    bx.resize(n);
    by.resize(n);
    bz.resize(n);
    br.resize(n);
    for (std::size_t q = 0; q < n; ++q) {
      const std::int32_t j = g.items[q];
      bx[q] = X[j];
      by[q] = Y[j];
      bz[q] = Z[j];
      br[q] = R[j];
    }
  }

#pragma omp parallel num_threads(nt)
  {
    int t = 0;
#ifdef _OPENMP
    t = omp_get_thread_num();
#endif
    std::vector<std::int32_t> cand(vec ? n + 8 : 0);
    auto& lf = loc_first[t];
    auto& ls = loc_second[t];
    auto& lc = loc_code[t];
    lf.clear();
    ls.clear();
    lc.clear();
    for (std::size_t ii = chunk_begin[t]; ii < chunk_begin[t + 1]; ++ii) {
      const std::int32_t i = static_cast<std::int32_t>(ii);
      const int c = g.cell_of[ii];
      const int cx = c % g.nx, cy = (c / g.nx) % g.ny, cz = c / (g.nx * g.ny);
      for (int oz = -1; oz <= 1; ++oz) {
        const int kz = cz + oz;
        if (kz < 0 || kz >= g.nz) continue;
        for (int oy = -1; oy <= 1; ++oy) {
          int ky = cy + oy, wy = 0;
          if (ky < 0) { ky += g.ny; wy = -1; }
          else if (ky >= g.ny) { ky -= g.ny; wy = 1; }
          for (int ox = -1; ox <= 1; ++ox) {
            int kx = cx + ox, wx = 0;
            if (kx < 0) { kx += g.nx; wx = -1; }
            else if (kx >= g.nx) { kx -= g.nx; wx = 1; }
            const std::uint8_t code = PeriodicBox::code(wx, wy);
            const int k = kx + g.nx * (ky + g.ny * kz);
            const double shx = sx[code], shy = sy[code];
#if GRANRT_DEM_AVX512
            if (vec) {
              // Items are increasing within a cell: only those after i can pair with it.
              const std::int32_t q1 = g.start[k + 1];
              if (q1 == g.start[k] || g.items[q1 - 1] <= i) continue;
              const std::int32_t q0 = static_cast<std::int32_t>(
                  std::upper_bound(g.items.begin() + g.start[k], g.items.begin() + q1, i) - g.items.begin());
              const std::size_t m = scan_cell(i, X[i], Y[i], Z[i], R[i], shx, shy, skin, g.items.data(), bx.data(),
                                              by.data(), bz.data(), br.data(), q0, q1, cand.data(), 0);
              lf.insert(lf.end(), m, i);
              ls.insert(ls.end(), cand.begin(), cand.begin() + static_cast<std::ptrdiff_t>(m));
              lc.insert(lc.end(), m, code);
              continue;
            }
#endif
            for (std::int32_t q = g.start[k]; q < g.start[k + 1]; ++q) {
              const std::int32_t j = g.items[q];
              if (j <= i) continue;
              const double dx = X[i] - X[j] + shx, dy = Y[i] - Y[j] + shy, dz = Z[i] - Z[j];
              const double cut = R[i] + R[j] + skin;
              if (dx * dx + dy * dy + dz * dz < cut * cut) {
                lf.push_back(i);
                ls.push_back(j);
                lc.push_back(code);
              }
            }
          }
        }
      }
    }
  }
  std::size_t total = 0;
  for (int t = 0; t < nt; ++t) total += loc_second[t].size();
  first_.resize(total);
  second_.resize(total);
  code_.resize(total);
  std::size_t o = 0;
  for (int t = 0; t < nt; ++t) {
    std::copy(loc_first[t].begin(), loc_first[t].end(), first_.begin() + static_cast<std::ptrdiff_t>(o));
    std::copy(loc_second[t].begin(), loc_second[t].end(), second_.begin() + static_cast<std::ptrdiff_t>(o));
    std::copy(loc_code[t].begin(), loc_code[t].end(), code_.begin() + static_cast<std::ptrdiff_t>(o));
    o += loc_second[t].size();
  }
  index(p);
  ++builds_;
  generation_ = next_generation();
}

void NeighborList::restore(const Particles& p, std::vector<std::int32_t> first, std::vector<std::int32_t> second,
                           std::vector<std::uint8_t> code, std::int64_t builds) {
  if (first.size() != second.size() || first.size() != code.size())
    throw RunError("neighbour list restore: inconsistent pair arrays");
  for (std::size_t k = 0; k < first.size(); ++k)
    if (first[k] < 0 || static_cast<std::size_t>(first[k]) >= p.n_moving || second[k] <= first[k] ||
        static_cast<std::size_t>(second[k]) >= p.size() || code[k] > 8 || (k > 0 && first[k] < first[k - 1]))
      throw RunError("neighbour list restore: invalid pair " + std::to_string(k));
  first_ = std::move(first);
  second_ = std::move(second);
  code_ = std::move(code);
  builds_ = builds;
  generation_ = next_generation();
  index(p);
}

void NeighborList::index(const Particles& p) {
  const std::size_t nm = p.n_moving, n = p.size();
  const std::size_t np = second_.size();
  spair_.resize(np);
  for (std::size_t k = 0; k < np; ++k)
    spair_[k] = static_cast<std::uint8_t>(p.species[first_[k]] * kNumSpecies + p.species[second_[k]]);
  offset_.assign(nm + 1, 0);
  for (std::size_t k = 0; k < np; ++k) ++offset_[first_[k] + 1];
  for (std::size_t i = 0; i < nm; ++i) offset_[i + 1] += offset_[i];
  t_offset_.assign(n + 1, 0);
  for (std::size_t k = 0; k < np; ++k) ++t_offset_[second_[k] + 1];
  for (std::size_t j = 0; j < n; ++j) t_offset_[j + 1] += t_offset_[j];
  t_pairs_.resize(np);
  std::vector<std::int64_t> fill(t_offset_.begin(), t_offset_.end() - 1);
  for (std::size_t k = 0; k < np; ++k) t_pairs_[fill[second_[k]]++] = static_cast<std::int64_t>(k);
  t_first_.resize(np);
  t_code_.resize(np);
  for (std::size_t q = 0; q < np; ++q) {
    t_first_[q] = first_[t_pairs_[q]];
    t_code_[q] = static_cast<std::uint8_t>(8 - code_[t_pairs_[q]]);  // (s_x, s_y) -> (-s_x, -s_y)
  }
}

}  // namespace granrt::dem
