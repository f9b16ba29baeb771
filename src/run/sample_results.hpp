// The headline numbers of a specimen test (SPEC 8) from its recorded rows: final strains,
// the dilation gradient s = dH/d|E| over the steady part of the record (|E| from half its
// final value to the end, Eq. 6.2), sphere porosity and coordination, and for a test at
// constant platen speed the moduli E, nu, K, G by regression with the mean-field bulk
// modulus (Eq. 5.15) beside the measured one, and the top and bottom platen stresses with
// their relative difference, at the end and averaged over the second half of the loading
// (the loading-rate check of experiment E2; the average is free of the stress waves).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/engine.hpp"
#include "output/json.hpp"
#include "run/sample_gauges.hpp"
#include "scene/scene.hpp"

namespace dem {

class SampleSeries {
 public:
  SampleSeries(int top_wall, int bottom_wall) : top_wall_(top_wall), bottom_wall_(bottom_wall) {}
  void add(double axial_strain, const SampleReading& r, const Measurements& m);
  // A resumed run: the series so far from its history (columns axial_strain, radial_strain,
  // walls/top/stress, walls/bottom/stress) and the reading of the restored state.
  void restore(const std::string& history_path, std::int64_t rows, const SampleReading& last);
  // Adds the results to `results` (summary.json).
  void report(JsonValue& results, const Scene& scene) const;

 private:
  JsonValue platen_stresses_json() const;
  int top_wall_, bottom_wall_;
  std::vector<double> e33_, e11_, sigma33_;  // extension positive; Pa compression positive
  std::vector<double> sigma_bottom_;         // Pa, bottom platen
  SampleReading last_;
};

}  // namespace dem
