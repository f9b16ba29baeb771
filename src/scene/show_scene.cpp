// Scene printing: one `key = value  # unit, meaning` line per Scene field, in the order and
// with the names that load_scene reads (docs/scene-reference.md has the same table).
#include "scene/show_scene.hpp"

#include <fmt/format.h>

#include <iterator>
#include <string_view>

namespace dem {
namespace {

// Shortest text that reads back to the same double; "20000000" would read back as a TOML
// integer, so integer-valued reals get a ".0" (nan and inf are TOML floats already).
std::string real(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
}

std::string vec(const Vec3d& v) {
  return "[" + real(v[0]) + ", " + real(v[1]) + ", " + real(v[2]) + "]";
}

std::string flags(const std::array<bool, 3>& v) {
  return fmt::format("[{}, {}, {}]", v[0], v[1], v[2]);
}

std::string counts(const std::array<int, 3>& v) {
  return fmt::format("[{}, {}, {}]", v[0], v[1], v[2]);
}

// A TOML basic string: quotes, backslashes and control characters escaped.
std::string text(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\u{:04X}", static_cast<unsigned>(u));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

class Printer {
 public:
  void header(std::string_view line) { out_ += fmt::format("\n{}\n", line); }
  // Comments start in one column so that the units read as a table.
  void key(std::string_view name, const std::string& value, std::string_view comment) {
    fmt::format_to(std::back_inserter(out_), "{:<40}  # {}\n", fmt::format("{} = {}", name, value),
                   comment);
  }
  template <class Int>
  void key(std::string_view name, Int value, std::string_view comment) {
    key(name, fmt::format("{}", value), comment);
  }
  void comment(std::string_view line) { out_ += fmt::format("# {}\n", line); }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

void show_wall(Printer& p, const WallSettings& w, bool hertz) {
  const bool platen = w.type != "cylinder";  // the loader's key set for each type
  p.header("[[wall]]");
  p.key("name", text(w.name), "-, unique wall name");
  p.key("type", text(w.type), "-, \"platen\" (finite disc) | \"cylinder\" (inward facing)");
  p.key("point", vec(w.point), platen ? "m, platen centre" : "m, a point on the cylinder axis");
  if (platen) p.key("normal", vec(w.normal), "-, unit platen normal, pointing into the sample");
  p.key("radius", real(w.radius), platen ? "m, platen disc radius" : "m, cylinder radius");
  if (!platen)
    p.key("height", real(w.height), "m, cylinder length along z from point (0: unbounded)");
  if (hertz) {
    if (w.youngs_modulus)
      p.key("youngs_modulus", real(*w.youngs_modulus), "Pa, wall Young's modulus (unset: balls')");
    if (w.poisson_ratio)
      p.key("poisson_ratio", real(*w.poisson_ratio), "-, wall Poisson's ratio (unset: balls')");
  } else {
    p.key("kn", real(w.kn), "N/m, wall normal stiffness");
    p.key("ks", real(w.ks), "N/m, wall shear stiffness");
  }
  p.key("friction", real(w.friction), "-, Coulomb coefficient at ball-wall contacts");
  if (platen) p.key("velocity", vec(w.velocity), "m/s, platen translation velocity (main stage)");
  if (!platen)
    p.key("radial_velocity", real(w.radial_velocity),
          "m/s, cylinder radius rate, positive = opening (main stage)");
  p.key("remove_at_step", w.remove_at_step, "steps, delete at this main-stage step (-1: never)");
  if (w.servo_stress)
    p.key("servo_stress", real(*w.servo_stress), "Pa, servo target stress (SPEC 6)");
  p.key("servo_relaxation", real(w.servo_relaxation), "-, servo relaxation factor alpha");
  p.key("servo_max_speed", real(w.servo_max_speed), "m/s, servo speed cap");
}

void show_pack(Printer& p, const PackSettings& pack) {
  p.header("[pack]");
  p.key("region", text(pack.region), "-, \"cylinder\" (between the platens) | \"box\" (domain)");
  p.key("porosity", real(pack.porosity), "-, target porosity n");
  p.key("count", pack.count, "balls, > 0 overrides the porosity-derived count");
  p.key("height", real(pack.height), "m, cylinder region height");
  p.key("diameter", real(pack.diameter), "m, cylinder region diameter");
  p.key("initial_radius_fraction", real(pack.initial_radius_fraction),
        "-, place balls at this fraction of their radius");
  p.key("grow_steps", pack.grow_steps, "steps, to expand the radii to full size");
  p.key("settle_steps", pack.settle_steps, "steps, frictionless settling after expansion");
  p.key("local_damping", real(pack.local_damping), "-, local damping while growing and settling");
  p.key("tile", counts(pack.tile), "-, replicate a periodic box pack nx, ny, nz times");
  p.key("scale", real(pack.scale),
        "-, specimen size factor on every length above and of the walls (already applied)");
}

void show_ball(Printer& p, const BallSettings& b) {
  p.header("[[ball]]");
  p.key("position", vec(b.position), "m, centre");
  p.key("radius", real(b.radius), "m");
  p.key("velocity", vec(b.velocity), "m/s");
  p.key("spin", vec(b.spin), "rad/s, angular velocity");
  p.key("fixed", fmt::format("{}", b.fixed), "-, never moves");
}

void show_burgers_set(Printer& p, std::string_view table, const BurgersSet& b) {
  p.header(fmt::format("[{}]", table));
  p.key("km", real(b.km), "N/m, Maxwell spring K0");
  p.key("cm", real(b.cm), "N s/m, Maxwell dashpot C_inf");
  p.key("kk", real(b.kk), "N/m, Kelvin spring K1");
  p.key("ck", real(b.ck), "N s/m, Kelvin dashpot C1");
}

void show_contact(Printer& p, const ContactSettings& c) {
  p.header("[contact]");
  p.key("model", text(c.model),
        "-, contact law: \"linear\" | \"burgers\" | \"burgers-modified\" (SPEC 5) | "
        "\"hertz-mindlin\"");
  p.key("stiffness", text(c.stiffness),
        "-, \"series\": K = kA kB/(kA+kB) | \"contact\": material values");
  p.key("normal_damping", real(c.normal_damping),
        "-, viscous dashpot, fraction of critical (0: none; walls too)");
  p.key("shear_damping", real(c.shear_damping),
        "-, viscous dashpot, fraction of critical (0: none; walls too)");
  if (c.model == "burgers" || c.model == "burgers-modified") {
    p.header("[contact.burgers]");
    if (c.model == "burgers-modified")
      p.key("compression_stiffness", real(c.burgers.compression_stiffness),
            "N/m, Ec: elastic compression of the modified model");
    if (c.model == "burgers")
      show_burgers_set(p, "contact.burgers.compression", c.burgers.compression);
    show_burgers_set(p, "contact.burgers.tension", c.burgers.tension);
    show_burgers_set(p, "contact.burgers.shear", c.burgers.shear);
  }
  p.header("[contact.film]");
  p.key("enabled", fmt::format("{}", c.film.enabled), "-, film geometry factor (SPEC 5.5)");
  p.key("half_thickness", real(c.film.half_thickness), "m, T0 at film formation");
  p.key("aspect_ratio", real(c.film.aspect_ratio), "-, A_init = d/T at formation");
  p.key("a0", real(c.film.a0), "-, A0 of T_TF(A) = (A/A0)^((n+1)/n) + 1");
  p.key("creep_exponent", real(c.film.creep_exponent), "-, n");
}

void show_bonds(Printer& p, const BondSettings& b) {
  p.header("[bonds]");
  p.key("enabled", fmt::format("{}", b.enabled), "-, bond every contact at the main stage start");
  if (b.grain_normal_strength > 0)
    p.key("grain_normal_strength", real(b.grain_normal_strength), "Pa, phi_n = 4 sigma_c R^2");
  else
    p.key("normal_strength", real(b.normal_strength), "N, phi_n (mean)");
  if (b.grain_shear_strength > 0)
    p.key("grain_shear_strength", real(b.grain_shear_strength), "Pa, phi_s = 4 tau_c R^2");
  else
    p.key("shear_strength", real(b.shear_strength), "N, phi_s (mean)");
  p.key("normal_strength_sd", real(b.normal_strength_sd), "N, standard deviation of phi_n");
  p.key("shear_strength_sd", real(b.shear_strength_sd), "N, standard deviation of phi_s");
  p.key("seed", b.seed, "-, strength draws and bond removal");
  p.key("bond_new_contacts", fmt::format("{}", b.bond_new_contacts),
        "-, contacts that form later bond too");
  p.key("remove_fraction", real(b.remove_fraction), "-, fraction of bonds removed before loading");
  if (b.removed_friction)
    p.key("removed_friction", real(*b.removed_friction),
          "-, Coulomb coefficient of removed-bond contacts");
  p.key("unbonded_shear", text(b.unbonded_shear),
        "-, shear of Burgers contacts without an intact bond: burgers | frictional");
}

}  // namespace

std::string show_scene(const Scene& s) {
  Printer p;
  p.comment(fmt::format("Scene from {}, fully resolved: every key, defaults included.",
                        s.source.empty() ? "(unknown source)" : s.source));
  p.comment("Units SI; `# unit, meaning` per key; reference: docs/scene-reference.md.");

  p.header("[run]");
  p.key("name", text(s.run.name), "-, run name");
  p.key("protocol", text(s.run.protocol), "-, \"compress\" (walls/box as prescribed) | \"cycle\"");
  p.key("steps", s.run.steps, "steps, length of the main stage (0: use time)");
  p.key("time", real(s.run.time), "s, simulated time of the main stage (0: use steps)");
  p.key("max_axial_strain", real(s.run.max_axial_strain),
        "-, stop when |platen strain| reaches this (0: off)");
  p.key("history_every", s.run.history_every, "steps, between history records");
  p.key("snapshot_every", s.run.snapshot_every,
        "steps, between snapshots (DIR/snapshots.xdmf; 0: none)");
  p.key("max_kinetic_growth", real(s.run.max_kinetic_growth),
        "-, stop when the kinetic energy exceeds the stored one after growing this many times");
  p.key("guard", text(s.run.guard),
        "-, a tripped stability check: \"stop\" (exit 3) | \"warn\" (non-finite always stops)");
  p.key("max_overlap", real(s.run.max_overlap),
        "-, guard: largest overlap / radius of the smaller ball (0: off)");
  p.key("max_burgers_step", real(s.run.max_burgers_step),
        "-, guard: largest dt K/C of a Burgers element (0: off)");
  p.key("servo_every", s.run.servo_every, "steps, between servo updates");
  p.key("gauge_thickness", real(s.run.gauge_thickness),
        "-, radial gauge band height / sample height");
  p.key("max_strain_rate", real(s.run.max_strain_rate),
        "1/s, failure stop on the axial strain rate (0: off)");
  p.key("failure_rate_ratio", real(s.run.failure_rate_ratio),
        "-, failure stop at this x the slowest rate (0: off)");
  p.key("failure_window", s.run.failure_window,
        "history records, span of the strain rate of the failure stops");
  p.key("deviator_stress", real(s.run.deviator_stress), "Pa, triaxial creep deviator q (0: off)");
  p.key("stress_ratio", real(s.run.stress_ratio), "-, triaxial creep stress ratio eta = Sm/q");
  p.key("backend", text(s.run.backend), "-, \"default\" | \"serial\" | \"openmp\" | \"cuda\"");
#ifdef DEM_SINGLE_PRECISION  // no Kokkos header here: scene parsing is host-only
  const std::string own = "float";
#else
  const std::string own = "double";
#endif
  p.key("precision", text(s.run.precision.empty() ? own : s.run.precision),
        "-, \"double\" | \"float\" state and forces (unset: this build's, " + own + ")");
  p.key("seed", s.run.seed, "-, random seed (packing)");

  const bool hertz = s.contact.model == "hertz-mindlin";
  p.header("[material]");
  p.key("radius", real(s.material.radius), "m, ball radius (mean when radius_spread > 0)");
  p.key("radius_spread", real(s.material.radius_spread),
        "-, relative half-width of a uniform radius distribution");
  p.key("density", real(s.material.density), "kg/m^3, grain density before scaling");
  p.key("density_scale", real(s.material.density_scale),
        "-, mass multiplier (dt grows with its sqrt)");
  if (hertz) {
    p.key("youngs_modulus", real(s.material.youngs_modulus), "Pa, Young's modulus E of the balls");
    p.key("poisson_ratio", real(s.material.poisson_ratio), "-, Poisson's ratio nu");
    p.key("restitution", real(s.material.restitution),
          "-, restitution coefficient e of impacts (1: no damping)");
  } else {
    p.key("kn", real(s.material.kn), "N/m, ball normal (compressive) stiffness");
    if (s.material.kt)
      p.key("kt", real(*s.material.kt), "N/m, tensile normal stiffness of bonded contacts");
    p.key("ks", real(s.material.ks), "N/m, ball shear stiffness");
  }
  p.key("friction", real(s.material.friction), "-, Coulomb coefficient at ball-ball contacts");

  show_contact(p, s.contact);
  show_bonds(p, s.bonds);

  p.header("[motion]");
  p.key("gravity", vec(s.motion.gravity), "m/s^2, gravitational acceleration");
  p.key("local_damping", real(s.motion.local_damping), "-, local damping alpha (0: off)");

  p.header("[timestep]");
  p.key("safety", real(s.timestep.safety), "-, dt = safety * t_crit");
  p.key("fixed", real(s.timestep.fixed), "s, > 0 uses this dt instead of the estimate");
  p.key("update_every", s.timestep.update_every,
        "steps, between dt re-estimates (0: once per stage)");

  p.header("[neighbour]");
  p.key("skin", real(s.neighbour.skin), "-, Verlet skin as a fraction of the mean diameter");

  p.header("[domain]");
  p.key("periodic", flags(s.domain.periodic), "-, periodic x, y, z");
  p.key("lo", vec(s.domain.lo), "m, box lower corner (periodic axes only)");
  p.key("hi", vec(s.domain.hi), "m, box upper corner (periodic axes only)");
  p.key("strain_rate", vec(s.domain.strain_rate), "1/s, affine deformation of periodic axes");

  if (!s.pack.file.empty()) {
    p.header("[pack]");
    p.key("file", text(s.pack.file), "-, ball file the balls are read from (docs/ball-files.md)");
  } else if (s.balls.empty()) {
    show_pack(p, s.pack);
  }

  p.header("[prepare]");
  const PrepareSettings& q = s.prepare;
  p.key("enabled", fmt::format("{}", q.enabled), "-, specimen preparation after packing (SPEC 7)");
  p.key("target_stress", real(q.target_stress), "Pa, isotropic stress the radii are reduced to");
  p.key("equilibrium_ratio", real(q.equilibrium_ratio),
        "-, unbalanced / mean contact force counted as equilibrium");
  p.key("check_every", q.check_every, "steps, between equilibrium checks");
  p.key("max_settle_steps", q.max_settle_steps, "steps, allowed for one equilibration");
  p.key("max_reductions", q.max_reductions, "-, radius-reduction rounds allowed");
  p.key("min_contacts", q.min_contacts, "-, contacts every ball must end with");
  p.key("enlarge_factor", real(q.enlarge_factor), "-, radius factor for a ball with too few");
  p.key("max_enlarge_rounds", q.max_enlarge_rounds, "-, enlargement rounds allowed");
  p.key("max_loose_fraction", real(q.max_loose_fraction),
        "-, share of balls that may keep too few contacts after them (warning)");
  p.key("finish", text(q.finish), "-, \"remove-lateral\" | \"isotropic-servo\" | \"none\"");
  p.key("lateral_wall", text(q.lateral_wall), "-, wall deleted by \"remove-lateral\"");
  p.key("confining_stress", real(q.confining_stress), "Pa, \"isotropic-servo\" target");

  p.header("[clumps]");
  const ClumpSettings& c = s.clumps;
  p.key("enabled", fmt::format("{}", c.enabled),
        "-, protocol C1: replace the prepared spheres by two-ball clumps");
  p.key("size_ratio", real(c.size_ratio), "-, small / large member diameter");
  p.key("volume_factor", real(c.volume_factor), "-, clump volume / volume of the sphere replaced");
  p.key("seed", c.seed, "-, random orientations");
  p.key("compaction_stress", real(c.compaction_stress),
        "Pa, top platen servo with the lateral wall fixed");
  p.key("release_stress", real(c.release_stress), "Pa, the platen is released to this");
  p.key("release_stages", c.release_stages, "-, geometric servo stages of the release");
  p.key("max_stage_steps", c.max_stage_steps, "steps, allowed per servo stage");
  p.key("height_to_diameter", real(c.height_to_diameter), "-, trim target H:D (0: no trim)");
  p.key("top_wall", text(c.top_wall), "-, the servo-controlled platen");

  for (const WallSettings& w : s.walls) show_wall(p, w, hertz);
  if (s.pack.file.empty())
    for (const BallSettings& b : s.balls) show_ball(p, b);
  return p.take();
}

}  // namespace dem
