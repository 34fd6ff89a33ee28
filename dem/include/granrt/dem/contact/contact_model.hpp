#pragma once
// Which contact law a run uses: one normal and one tangential sub-model, chosen by the case
// keys dem.contact.normal and dem.contact.tangential (common/src/schema/dem_keys.cpp), named as
// the LAMMPS `pair_style granular` sub-model keywords they reproduce (model.md §2 is hooke with
// linear_history). Lane-neutral: the laws themselves are in the files contact_law.hpp includes.
//
// The force pass is compiled once per model (a template parameter ModelTag<N, T>), and
// with_model() picks the instantiation once per pass, so no contact ever branches on the model.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

namespace granrt::dem::contact {

/// Normal sub-models: hooke = linear spring-dashpot (hooke_normal_law.hpp), hertz = Hertz spring
/// with Tsuji damping (hertz_normal_law.hpp).
enum class NormalModel : std::uint8_t { kHooke, kHertz };
/// Tangential sub-models: linear_history = Cundall-Strack spring with Coulomb cap
/// (linear_history_tangential_law.hpp), linear_nohistory = viscous with Coulomb cap
/// (linear_nohistory_tangential_law.hpp).
enum class TangentialModel : std::uint8_t { kLinearHistory, kLinearNoHistory };

struct ContactModel {
  NormalModel normal = NormalModel::kHooke;
  TangentialModel tangential = TangentialModel::kLinearHistory;
  bool operator==(const ContactModel&) const = default;
};

/// The LAMMPS pair granular keyword of a sub-model (also the case key's value).
inline const char* keyword(NormalModel m) { return m == NormalModel::kHertz ? "hertz" : "hooke"; }
inline const char* keyword(TangentialModel m) {
  return m == TangentialModel::kLinearNoHistory ? "linear_nohistory" : "linear_history";
}
inline std::optional<NormalModel> normal_model(const std::string& s) {
  if (s == "hooke") return NormalModel::kHooke;
  if (s == "hertz") return NormalModel::kHertz;
  return std::nullopt;
}
inline std::optional<TangentialModel> tangential_model(const std::string& s) {
  if (s == "linear_history") return TangentialModel::kLinearHistory;
  if (s == "linear_nohistory") return TangentialModel::kLinearNoHistory;
  return std::nullopt;
}

/// A model as a type: the template argument of the force pass and of sphere_contact/floor_contact.
template <NormalModel N, TangentialModel T>
struct ModelTag {
  static constexpr NormalModel normal = N;
  static constexpr TangentialModel tangential = T;
};
using DefaultModel = ModelTag<NormalModel::kHooke, TangentialModel::kLinearHistory>;

/// f(ModelTag<N, T>{}) for the model m: the one run-time choice of the law.
template <NormalModel N, class F>
decltype(auto) with_tangential(TangentialModel t, F&& f) {
  switch (t) {
    case TangentialModel::kLinearNoHistory:
      return f(ModelTag<N, TangentialModel::kLinearNoHistory>{});
    case TangentialModel::kLinearHistory:
    default:
      return f(ModelTag<N, TangentialModel::kLinearHistory>{});
  }
}
template <class F>
decltype(auto) with_model(ContactModel m, F&& f) {
  switch (m.normal) {
    case NormalModel::kHertz:
      return with_tangential<NormalModel::kHertz>(m.tangential, std::forward<F>(f));
    case NormalModel::kHooke:
    default:
      return with_tangential<NormalModel::kHooke>(m.tangential, std::forward<F>(f));
  }
}

}  // namespace granrt::dem::contact
