// Structure-of-arrays particle store: insertion and permutation of every field.
// Mass m = rho 4/3 pi r^3 (kg), inertia of a solid sphere I = 2/5 m r^2 (kg m^2).
#include "granrt/dem/particles.hpp"

#include <numbers>

namespace granrt::dem {

namespace {
template <class T>
void insert_at(std::vector<T>& v, std::size_t k, T value) {
  v.insert(v.begin() + static_cast<std::ptrdiff_t>(k), value);
}

template <class T>
void permute_prefix(std::vector<T>& v, const std::vector<std::size_t>& order, std::vector<T>& scratch) {
  scratch.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(order.size()));
  for (std::size_t k = 0; k < order.size(); ++k) v[k] = scratch[order[k]];
}
}  // namespace

std::size_t Particles::add(std::int8_t sp, double r, double density, double px, double py, double pz,
                           std::int64_t pid) {
  const bool frozen = sp == kBase;
  const std::size_t k = frozen ? size() : n_moving;
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  for (auto* v : {&x, &x0}) insert_at(*v, k, px);
  for (auto* v : {&y, &y0}) insert_at(*v, k, py);
  for (auto* v : {&z, &z0}) insert_at(*v, k, pz);
  for (auto* v : {&vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &hwx, &hwy, &hwz})
    insert_at(*v, k, 0.0);
  insert_at(radius, k, r);
  insert_at(mass, k, m);
  insert_at(inv_mass, k, frozen ? 0.0 : 1.0 / m);
  insert_at(inv_inertia, k, frozen ? 0.0 : 1.0 / (0.4 * m * r * r));
  insert_at(image_x, k, std::int32_t{0});
  insert_at(image_y, k, std::int32_t{0});
  insert_at(id, k, pid);
  insert_at(species, k, sp);
  if (!frozen) ++n_moving;
  return k;
}

void Particles::permute_moving(const std::vector<std::size_t>& order) {
  std::vector<double> sd;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius, &mass, &inv_mass,
                  &inv_inertia, &x0, &y0, &z0, &hwx, &hwy, &hwz})
    permute_prefix(*v, order, sd);
  std::vector<std::int32_t> si;
  permute_prefix(image_x, order, si);
  permute_prefix(image_y, order, si);
  std::vector<std::int64_t> sl;
  permute_prefix(id, order, sl);
  std::vector<std::int8_t> ss;
  permute_prefix(species, order, ss);
}

void Particles::remove_base() {
  const std::size_t n = n_moving;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius, &mass, &inv_mass,
                  &inv_inertia, &x0, &y0, &z0, &hwx, &hwy, &hwz})
    v->resize(n);
  image_x.resize(n);
  image_y.resize(n);
  id.resize(n);
  species.resize(n);
}

void Particles::clear() { *this = Particles{}; }

}  // namespace granrt::dem
