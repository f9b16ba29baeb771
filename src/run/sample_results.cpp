#include "run/sample_results.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "measure/strain_measures.hpp"
#include "output/history_writer.hpp"
#include "protocol/scene_setup.hpp"

namespace dem {

void SampleSeries::add(double axial_strain, const SampleReading& r, const Measurements& m) {
  e33_.push_back(axial_strain);
  e11_.push_back(r.radial_strain);
  sigma33_.push_back(top_wall_ >= 0 ? m.walls[top_wall_].stress : 0.0);
  sigma_bottom_.push_back(bottom_wall_ >= 0 ? m.walls[bottom_wall_].stress : 0.0);
  last_ = r;
}

void SampleSeries::restore(const std::string& history_path, std::int64_t rows,
                           const SampleReading& last) {
  auto column = [&](const std::string& name) {
    std::vector<double> v = HistoryWriter::read_column(history_path, name);
    if (static_cast<std::int64_t>(v.size()) < rows)
      throw std::runtime_error("history '" + history_path + "': column " + name + " is short");
    v.resize(rows);
    return v;
  };
  e33_ = column("axial_strain");
  e11_ = column("radial_strain");
  sigma33_ = top_wall_ >= 0 ? column("walls/top/stress") : std::vector<double>(rows, 0.0);
  sigma_bottom_ =
      bottom_wall_ >= 0 ? column("walls/bottom/stress") : std::vector<double>(rows, 0.0);
  last_ = last;
}

namespace {

JsonValue fit_json(const LinearFit& f) {
  JsonValue j = JsonValue::object();
  j["slope"] = f.slope;
  j["intercept"] = f.intercept;
  j["r2"] = f.r2;
  j["points"] = f.points;
  return j;
}

bool prescribed_platen_speed(const Scene& scene) {
  for (const WallSettings& w : scene.walls)
    if (w.name == "top") return !w.servo_stress && w.velocity != Vec3d{0.0, 0.0, 0.0};
  return false;
}

}  // namespace

// Inertia makes the moving platen carry more than the fixed one (SPEC 9, E2).
JsonValue SampleSeries::platen_stresses_json() const {
  const auto relative = [](double top, double bottom) {
    const double mean = 0.5 * (top + bottom);
    return mean != 0 ? (top - bottom) / mean : 0.0;
  };
  JsonValue j = JsonValue::object();
  j["top_Pa"] = sigma33_.back();
  j["bottom_Pa"] = sigma_bottom_.back();
  j["relative_difference"] = relative(sigma33_.back(), sigma_bottom_.back());
  const double half = 0.5 * std::abs(e33_.back());
  double sum = 0;
  int rows = 0;
  for (std::size_t k = 0; k < e33_.size(); ++k)
    if (std::abs(e33_[k]) >= half) sum += relative(sigma33_[k], sigma_bottom_[k]), ++rows;
  j["mean_relative_difference"] = rows > 0 ? sum / rows : 0.0;
  j["mean_rows"] = rows;
  return j;
}

void SampleSeries::report(JsonValue& results, const Scene& scene) const {
  results["radial_strain"] = last_.radial_strain;
  results["volumetric_strain"] = last_.volumetric_strain;
  results["distortional_strain"] = last_.distortional_strain;
  for (const auto& [name, m] :
       {std::pair{"sphere_lower", &last_.lower}, {"sphere_upper", &last_.upper}}) {
    JsonValue j = JsonValue::object();
    j["porosity"] = m->porosity;
    j["coordination_number"] = m->coordination;
    j["balls_inside"] = m->balls_inside;
    results[name] = j;
  }
  if (prescribed_platen_speed(scene) && !e33_.empty() && top_wall_ >= 0 && bottom_wall_ >= 0)
    results["platen_stresses"] = platen_stresses_json();
  if (e33_.size() < 4) return;
  const double e_end = std::abs(distortional_strain(e11_.back(), e33_.back()));
  try {
    const LinearFit s = dilation_gradient(e11_, e33_, 0.5 * e_end, e_end);
    JsonValue j = fit_json(s);
    j["abs_E_window"] = JsonValue::array();
    j["abs_E_window"].push_back(0.5 * e_end);
    j["abs_E_window"].push_back(e_end);
    results["dilation_gradient"] = j;
  } catch (const std::invalid_argument&) {
    // Fewer than two rows in the window: no gradient to report.
  }
  if (!prescribed_platen_speed(scene)) return;
  try {
    const ElasticModuli mod = elastic_moduli(e33_, e11_, sigma33_);
    JsonValue j = JsonValue::object();
    j["young_Pa"] = mod.young;
    j["poisson"] = mod.poisson;
    j["bulk_Pa"] = mod.bulk;
    j["shear_Pa"] = mod.shear;
    j["stress_fit"] = fit_json(mod.stress_fit);
    j["radial_fit"] = fit_json(mod.radial_fit);
    const double n = 0.5 * (last_.lower.porosity + last_.upper.porosity);
    const double c = 0.5 * (last_.lower.coordination + last_.upper.coordination);
    const LinearLaw lin = ball_contact_law(scene);
    j["mean_field_bulk_Pa"] = mean_field_bulk_modulus(n, c, scene.material.radius, lin.kn);
    results["moduli"] = j;
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace dem
