// The ball-ball contact laws a scene can choose (SPEC 5), each a compile-time policy
// (kernels/contact/linear.hpp, kernels/contact/composed_law.hpp,
// kernels/contact/hertz_mindlin.hpp). The engine dispatches
// once per call on the alternative held; every alternative has its own instantiation of
// the kernels in src/engine/laws/.
#pragma once

#include <variant>

#include "kernels/contact/composed_law.hpp"
#include "kernels/contact/hertz_mindlin.hpp"
#include "kernels/contact/linear.hpp"
#include "kernels/contact/wall_law.hpp"

namespace dem {

// SPEC 5.2 + 5.3: linear with separate compressive and tensile stiffness, bonded.
using BondedLinearLaw = ComposedLaw<SplitLinearNormal, LinearShear, true>;

// SPEC 5.4 (+ 5.5 with Film): default (ElasticCompression = false) or modified Burgers.
template <bool ElasticCompression, bool Film, bool Bonds>
using BurgersLaw = ComposedLaw<BurgersNormal<ElasticCompression, Film>, BurgersShear, Bonds>;

using BallLaw = std::variant<LinearLaw, BondedLinearLaw, BurgersLaw<false, false, false>,
                             BurgersLaw<false, false, true>, BurgersLaw<true, false, false>,
                             BurgersLaw<true, false, true>, BurgersLaw<false, true, true>,
                             BurgersLaw<true, true, true>, HertzMindlinLaw>;

// Coulomb coefficient of unbonded contacts, whichever law is held.
inline double friction_of(const BallLaw& law) {
  return std::visit([](const auto& l) { return static_cast<double>(l.mu); }, law);
}
inline void set_friction_of(BallLaw& law, double mu) {
  std::visit([mu](auto& l) { l.mu = static_cast<Real>(mu); }, law);
}
inline bool has_bonds(const BallLaw& law) {
  return std::visit([](const auto& l) { return std::decay_t<decltype(l)>::kBonds; }, law);
}

}  // namespace dem
