// The keys of the grains and their contacts: [material], [contact], [contact.burgers] and its
// sets, [contact.film], [bonds] (scene_schema.hpp).
#include "scene/scene_schema.hpp"

namespace dem::scene_schema {

using namespace scene_detail;  // the ranges

const TableSchema<MaterialSettings>& material_schema() {
  using S = MaterialSettings;
  static const TableSchema<S> schema{
      "material",
      "5.1",
      {
          {.name = "radius",
           .field = &S::radius,
           .unit = "m",
           .range = kPositive,
           .spec = "2",
           .brief = "ball radius (mean when radius_spread > 0)",
           .meaning = "ball radius (mean when `radius_spread` > 0)"},
          {.name = "radius_spread",
           .field = &S::radius_spread,
           .range = kUnitBelowOne,
           .spec = "-",
           .brief = "relative half-width of a uniform radius distribution",
           .meaning = "relative half-width of a uniform radius distribution. A pack whose "
                      "solid fraction, balls x mean volume (4/3) pi R^3 (1 + spread^2) / region "
                      "volume, would exceed 1 is refused (exit 2; the porosity-derived count "
                      "takes every ball at R)"},
          {.name = "density",
           .field = &S::density,
           .unit = "kg/m^3",
           .range = kPositive,
           .spec = "2",
           .brief = "grain density before scaling"},
          {.name = "density_scale",
           .field = &S::density_scale,
           .range = kPositive,
           .spec = "4",
           .brief = "mass multiplier (dt grows with its sqrt)",
           .meaning = "mass multiplier (SPEC 4); the stable dt grows with its square root"},
          {.name = "kn",
           .field = &S::kn,
           .unit = "N/m",
           .range = kPositive,
           .applies = Applies::stiffness_models,
           .brief = "ball normal (compressive) stiffness",
           .meaning = "ball normal (compressive, Kc) stiffness (per ball for `series`, the "
                      "contact value for `contact`); also the packing law of every model"},
          {.name = "kt",
           .field = &S::kt,
           .unit = "N/m",
           .range = kPositive,
           .applies = Applies::stiffness_models,
           .default_text = "unset (= `kn`)",
           .spec = "5.2",
           .brief = "tensile normal stiffness of bonded contacts",
           .meaning = "tensile normal stiffness Kt of bonded linear contacts (SPEC 5.2, Eq. "
                      "5.17; as `kn` for `series`/`contact`); only with `[bonds] enabled = "
                      "true` and `model = \"linear\"`"},
          {.name = "ks",
           .field = &S::ks,
           .unit = "N/m",
           .range = kNonNegative,
           .applies = Applies::stiffness_models,
           .brief = "ball shear stiffness",
           .meaning = "ball shear stiffness (as `kn`)"},
          {.name = "youngs_modulus",
           .field = &S::youngs_modulus,
           .unit = "Pa",
           .range = kPositive,
           .applies = Applies::hertz,
           .required = "a number > 0 (Pa) for contact.model = \"hertz-mindlin\"",
           .spec = "-",
           .brief = "Young's modulus E of the balls",
           .meaning = "Young's modulus E of the balls; required with `hertz-mindlin`"},
          {.name = "poisson_ratio",
           .field = &S::poisson_ratio,
           .range = kPoisson,
           .applies = Applies::hertz,
           .spec = "-",
           .brief = "Poisson's ratio nu",
           .meaning = "Poisson's ratio nu of the balls"},
          {.name = "restitution",
           .field = &S::restitution,
           .range = kUnitAboveZero,
           .applies = Applies::hertz,
           .spec = "-",
           .brief = "restitution coefficient e of impacts (1: no damping)",
           .meaning = "restitution coefficient e of ball-ball and ball-wall impacts (1: no "
                      "damping)"},
          {.name = "friction",
           .field = &S::friction,
           .range = kNonNegative,
           .brief = "Coulomb coefficient at ball-ball contacts"},
      }};
  return schema;
}

const TableSchema<ContactSettings>& contact_schema() {
  using S = ContactSettings;
  static const TableSchema<S> schema{
      "contact",
      "5",
      {
          {.name = "model",
           .field = &S::model,
           .choices = {"linear", "burgers", "burgers-modified", "hertz-mindlin"},
           .brief = "contact law: \"linear\" | \"burgers\" | \"burgers-modified\" (SPEC 5) | "
                    "\"hertz-mindlin\"",
           .meaning =
               "ball-ball contact law: linear (SPEC 5.1; with bonds also 5.2), Burgers in "
               "compression, tension and shear (`burgers`, SPEC 5.4 \"default\"), elastic "
               "compression Ec with Burgers tension and shear (`burgers-modified`, SPEC 5.4 "
               "\"modified\"), or Hertz normal and Mindlin no-slip tangential forces from the "
               "elastic constants of `[material]` (`hertz-mindlin`, "
               "[contact-hertz-mindlin.md](contact-hertz-mindlin.md); placed balls only, no "
               "bonds, no film, no dashpots, no servo walls)"},
          {.name = "stiffness",
           .field = &S::stiffness,
           .choices = {"series", "contact"},
           .spec = "11",
           .brief = "\"series\": K = kA kB/(kA+kB) | \"contact\": material values",
           .meaning = "`series`: K = kA kB / (kA + kB) from the two entities; `contact`: the "
                      "material values are used directly. Applies to `material.kn/kt/ks` and "
                      "the walls; the Burgers parameters are always contact values"},
          {.name = "normal_damping",
           .field = &S::normal_damping,
           .range = kUnitClosed,
           .spec = "-",
           .brief = "viscous dashpot, fraction of critical (0: none; walls too)",
           .meaning = "viscous dashpot, fraction of critical (0: none); plain linear model "
                      "without bonds only; the ball-wall contacts take it too (m_eff = the "
                      "ball's mass); second order in dt for an isolated contact (the dashpot "
                      "uses the normal velocity at the force's time)"},
          {.name = "shear_damping",
           .field = &S::shear_damping,
           .range = kUnitClosed,
           .spec = "-",
           .brief = "viscous dashpot, fraction of critical (0: none; walls too)",
           .meaning = "viscous dashpot, fraction of critical (0: none); plain linear model "
                      "without bonds only; the ball-wall contacts take it too; first order in "
                      "dt (uses the half-step tangential velocity)"},
      }};
  return schema;
}

const TableSchema<BurgersSettings>& burgers_schema() {
  using S = BurgersSettings;
  static const TableSchema<S> schema{
      "contact.burgers",
      "5.4",
      {
          {.name = "compression_stiffness",
           .field = &S::compression_stiffness,
           .unit = "N/m",
           .range = kNonNegative,
           .allowed_text = "> 0 for `burgers-modified`, absent for `burgers`",
           .brief = "Ec: elastic compression of the modified model",
           .meaning = "Ec: compression is elastic, Fn = Ec U (modified model)"},
      }};
  return schema;
}

// Each of [contact.burgers.compression], [contact.burgers.tension], [contact.burgers.shear].
const TableSchema<BurgersSet>& burgers_set_schema() {
  using S = BurgersSet;
  static constexpr const char* kAll = "a number > 0 (all of km, cm, kk, ck are needed)";
  static const TableSchema<S> schema{
      "contact.burgers.<set>",
      "5.4",
      {
          {.name = "km",
           .field = &S::km,
           .unit = "N/m",
           .range = kPositive,
           .required = kAll,
           .brief = "Maxwell spring K0",
           .meaning = "Maxwell spring K0 (the instantaneous stiffness: it sets the critical "
                      "timestep, SPEC 4)"},
          {.name = "cm",
           .field = &S::cm,
           .unit = "N s/m",
           .range = kPositive,
           .required = kAll,
           .brief = "Maxwell dashpot C_inf"},
          {.name = "kk",
           .field = &S::kk,
           .unit = "N/m",
           .range = kPositive,
           .required = kAll,
           .brief = "Kelvin spring K1"},
          {.name = "ck",
           .field = &S::ck,
           .unit = "N s/m",
           .range = kPositive,
           .required = kAll,
           .brief = "Kelvin dashpot C1"},
      }};
  return schema;
}

const TableSchema<FilmSettings>& film_schema() {
  using S = FilmSettings;
  static const TableSchema<S> schema{
      "contact.film",
      "5.5",
      {
          {.name = "enabled",
           .field = &S::enabled,
           .brief = "film geometry factor (SPEC 5.5)",
           .meaning = "scale the tensile Burgers set by T_TF(A)/T_TF(A_init)"},
          {.name = "half_thickness",
           .field = &S::half_thickness,
           .unit = "m",
           .range = kPositive,
           .brief = "T0 at film formation",
           .meaning = "T0, film half-thickness when the contact forms (film thickness 2 T0 = "
                      "0.1 mm, the mix volumetrics for 0.94 mm grains)"},
          {.name = "aspect_ratio",
           .field = &S::aspect_ratio,
           .range = kPositive,
           .brief = "A_init = d/T at formation"},
          {.name = "a0",
           .field = &S::a0,
           .range = kPositive,
           .brief = "A0 of T_TF(A) = (A/A0)^((n+1)/n) + 1"},
          {.name = "creep_exponent",
           .field = &S::creep_exponent,
           .range = kPositive,
           .brief = "n",
           .meaning = "n (1 in the linear range)"},
      }};
  return schema;
}

const TableSchema<BondSettings>& bond_schema() {
  using S = BondSettings;
  // `dem show` prints the strength the scene gave: the grain stress when it is set.
  static constexpr auto direct_normal = [](const S& b) { return !(b.grain_normal_strength > 0); };
  static constexpr auto grain_normal = [](const S& b) { return b.grain_normal_strength > 0; };
  static constexpr auto direct_shear = [](const S& b) { return !(b.grain_shear_strength > 0); };
  static constexpr auto grain_shear = [](const S& b) { return b.grain_shear_strength > 0; };
  static const TableSchema<S> schema{
      "bonds",
      "5.3",
      {
          {.name = "enabled",
           .field = &S::enabled,
           .brief = "bond every contact at the main stage start",
           .meaning = "bond every touching contact at the start of the main stage"},
          {.name = "normal_strength",
           .field = &S::normal_strength,
           .unit = "N",
           .range = kNonNegativeOrInf,
           .brief = "phi_n (mean)",
           .meaning = "phi_n, mean tensile strength of a bond",
           .shown = direct_normal},
          {.name = "grain_normal_strength",
           .field = &S::grain_normal_strength,
           .unit = "Pa",
           .range = kNonNegativeOrInf,
           .brief = "phi_n = 4 sigma_c R^2",
           .meaning = "sigma_c: phi_n = 4 sigma_c R^2 (R = `material.radius`); give exactly one "
                      "of the two",
           .shown = grain_normal},
          {.name = "shear_strength",
           .field = &S::shear_strength,
           .unit = "N",
           .range = kNonNegativeOrInf,
           .brief = "phi_s (mean)",
           .meaning = "phi_s, mean shear strength",
           .shown = direct_shear},
          {.name = "grain_shear_strength",
           .field = &S::grain_shear_strength,
           .unit = "Pa",
           .range = kNonNegativeOrInf,
           .brief = "phi_s = 4 tau_c R^2",
           .meaning = "tau_c: phi_s = 4 tau_c R^2; give exactly one of the two",
           .shown = grain_shear},
          {.name = "normal_strength_sd",
           .field = &S::normal_strength_sd,
           .unit = "N",
           .range = kNonNegative,
           .brief = "standard deviation of phi_n",
           .meaning = "standard deviation of phi_n (normal distribution; 0: every bond has the "
                      "mean). Either sd > 0 stores each bond's phi_n and phi_s (16 bytes per "
                      "pair); with both 0 none are stored"},
          {.name = "shear_strength_sd",
           .field = &S::shear_strength_sd,
           .unit = "N",
           .range = kNonNegative,
           .brief = "standard deviation of phi_s"},
          {.name = "seed",
           .field = &S::seed,
           .brief = "strength draws and bond removal",
           .meaning = "seed of the strength draws and of the bond removal"},
          {.name = "bond_new_contacts",
           .field = &S::bond_new_contacts,
           .brief = "contacts that form later bond too",
           .meaning = "a pair that has never been bonded bonds when it touches (during the main "
                      "stage)"},
          {.name = "remove_fraction",
           .field = &S::remove_fraction,
           .range = kUnitClosed,
           .spec = "9",
           .brief = "fraction of bonds removed before loading",
           .meaning = "fraction of the bonds removed before loading: round(fraction x bonds), "
                      "chosen by a seeded hash of the pairs"},
          {.name = "removed_friction",
           .field = &S::removed_friction,
           .range = kNonNegative,
           .default_text = "`material.friction`",
           .spec = "9",
           .brief = "Coulomb coefficient of removed-bond contacts"},
          {.name = "unbonded_shear",
           .field = &S::unbonded_shear,
           .choices = {"burgers", "frictional"},
           .spec = "11",
           .brief = "shear of Burgers contacts without an intact bond: burgers | frictional",
           .meaning = "shear law of a Burgers contact without an intact bond (removed, broken "
                      "or never bonded): `burgers` keeps the shear Burgers element, capped at "
                      "mu Fn; `frictional` (SPEC 11, \"represented by frictional behaviour\") a "
                      "linear spring of stiffness `material.ks` (series or contact, as "
                      "`contact.stiffness`), capped at mu Fn; no tension either way. Only with "
                      "`[bonds] enabled = true` and a Burgers model; both run the AVX-512 pair "
                      "kernel where the build has it"},
      }};
  return schema;
}

}  // namespace dem::scene_schema
