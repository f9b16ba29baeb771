#include "run/tradeoff.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "output/history_writer.hpp"
#include "output/json.hpp"
#include "run/tradeoff_metrics.hpp"

namespace dem {

namespace {

// The main-stage history of one member: time from the stage start.
struct MemberHistory {
  TimeSeries axial, radial, unbalanced;
};

MemberHistory read_history(const std::string& run_dir) {
  const std::string path = run_dir + "/history.h5";
  MemberHistory h;
  const std::vector<double> t = time_from_first(HistoryWriter::read_column(path, "time"));
  const std::vector<std::string> columns = HistoryWriter::list_datasets(path);
  auto series = [&](const char* name) {
    TimeSeries s;
    if (std::find(columns.begin(), columns.end(), name) == columns.end()) return s;
    s.t = t;
    s.y = HistoryWriter::read_column(path, name);
    return s;
  };
  h.axial = series("axial_strain");
  h.radial = series("radial_strain");
  h.unbalanced = series("unbalanced_force_ratio");
  return h;
}

std::optional<double> number_at(const JsonValue& j, std::initializer_list<std::string_view> path) {
  const JsonValue* v = json_at(j, path);
  return v ? json_number(*v) : std::nullopt;
}

std::string status_of(const SweepResult& r) {
  const JsonValue* v = json_at(r.outcome.summary, {"status"});
  return v && json_string(*v) ? *json_string(*v) : "unknown";
}

// Everything reported for one member.
struct MemberRow {
  std::string value, status;
  int exit_code = 0;
  double n_particles = NAN, n_steps = NAN, simulated = NAN, wall = NAN, speed_up = NAN, pps = NAN;
  SeriesError axial, radial;
  std::optional<double> final_axial, final_radial, slope, young, poisson;
  double slope_error = NAN, young_error = NAN, poisson_error = NAN, peak_unbalanced = NAN;
};

std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : ""; }
std::string csv_number(std::optional<double> v) { return v ? csv_number(*v) : ""; }
std::string csv_text(const std::string& v) {  // RFC 4180: quoted, inner quotes doubled
  if (v.find_first_of(",\"") == std::string::npos) return v;
  std::string out = "\"";
  for (char c : v) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A short terminal cell: percentages for relative errors, "-" where absent.
std::string pct(double v) { return std::isfinite(v) ? fmt::format("{:.3g} %", 100.0 * v) : "-"; }
std::string num(double v, const char* spec = "{:.3g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : "-";
}

}  // namespace

std::size_t tradeoff_reference(const TradeoffOptions& o) {
  if (o.sweep.axes.size() != 1)
    throw std::invalid_argument("dem tradeoff: give exactly one --vary key.path=v1,v2,...");
  const SweepAxis& a = o.sweep.axes.front();
  if (a.values.size() < 2)
    throw std::invalid_argument("dem tradeoff: --vary " + a.key +
                                " needs at least two values to compare");
  if (o.reference) {
    const auto it = std::find(a.values.begin(), a.values.end(), *o.reference);
    if (it == a.values.end())
      throw std::invalid_argument("dem tradeoff: --reference '" + *o.reference +
                                  "' is not one of the --vary values of " + a.key);
    return static_cast<std::size_t>(it - a.values.begin());
  }
  if (const auto k = most_accurate_member(a.key, a.values)) return *k;
  throw std::invalid_argument("dem tradeoff: no default reference for " + a.key +
                              "; give --reference VALUE (the member taken as exact)");
}

int run_tradeoff(const TradeoffOptions& o) {
  const std::size_t ref = tradeoff_reference(o);
  const SweepAxis& axis = o.sweep.axes.front();
  std::vector<SweepResult> results;
  const int worst = run_sweep(o.sweep, &results);
  const SweepResult& rr = results.at(ref);
  if (status_of(rr) != "finished")
    throw std::runtime_error(fmt::format(
        "dem tradeoff: the reference member {} ended '{}' ({}); nothing to compare with",
        rr.out_dir, status_of(rr), rr.outcome.message));
  const MemberHistory rh = read_history(rr.out_dir);
  const JsonValue& rs = rr.outcome.summary;
  const double ref_time = number_at(rs, {"simulated_time_s"}).value_or(0.0);
  const double t_from = o.transient >= 0 ? o.transient : 0.1 * ref_time;
  const double ref_wall = number_at(rs, {"wall_time_s"}).value_or(NAN);

  std::vector<MemberRow> rows;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const SweepResult& r = results[k];
    const JsonValue& s = r.outcome.summary;
    MemberRow row;
    row.value = axis.values[k];
    row.status = status_of(r);
    row.exit_code = r.outcome.exit_code;
    row.n_particles = number_at(s, {"n_particles"}).value_or(NAN);
    row.n_steps = number_at(s, {"n_steps"}).value_or(NAN);
    row.simulated = number_at(s, {"simulated_time_s"}).value_or(NAN);
    row.wall = number_at(s, {"wall_time_s"}).value_or(NAN);
    row.speed_up = row.wall > 0 ? ref_wall / row.wall : NAN;
    row.pps = number_at(s, {"particle_steps_per_s"}).value_or(NAN);
    const MemberHistory h = read_history(r.out_dir);
    row.axial = series_error(rh.axial, h.axial, t_from);
    row.radial = series_error(rh.radial, h.radial, t_from);
    row.peak_unbalanced = peak_after(h.unbalanced, t_from);
    row.final_axial = number_at(s, {"results", "axial_strain"});
    row.final_radial = number_at(s, {"results", "radial_strain"});
    row.slope = number_at(s, {"results", "dilation_gradient", "slope"});
    row.young = number_at(s, {"results", "moduli", "young_Pa"});
    row.poisson = number_at(s, {"results", "moduli", "poisson"});
    row.slope_error =
        relative_difference(row.slope, number_at(rs, {"results", "dilation_gradient", "slope"}));
    row.young_error =
        relative_difference(row.young, number_at(rs, {"results", "moduli", "young_Pa"}));
    row.poisson_error =
        relative_difference(row.poisson, number_at(rs, {"results", "moduli", "poisson"}));
    rows.push_back(row);
  }

  std::string csv = "member," + axis.key +
                    ",reference,status,exit_code,n_particles,n_steps,simulated_time_s,"
                    "wall_time_s,speed_up,particle_steps_per_s,compared_from_s,compared_until_s,"
                    "axial_strain_rel_l2,axial_strain_rel_max,radial_strain_rel_l2,"
                    "radial_strain_rel_max,axial_strain,radial_strain,dilation_gradient,"
                    "dilation_gradient_rel_error,young_Pa,young_rel_error,poisson,"
                    "poisson_rel_error,peak_unbalanced_force_ratio\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const MemberRow& m = rows[k];
    csv += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
        results[k].member.name, csv_text(m.value), k == ref ? 1 : 0, m.status, m.exit_code,
        csv_number(m.n_particles), csv_number(m.n_steps), csv_number(m.simulated),
        csv_number(m.wall), csv_number(m.speed_up), csv_number(m.pps), csv_number(t_from),
        csv_number(m.axial.until), csv_number(m.axial.relative_l2),
        csv_number(m.axial.relative_max), csv_number(m.radial.relative_l2),
        csv_number(m.radial.relative_max), csv_number(m.final_axial), csv_number(m.final_radial),
        csv_number(m.slope), csv_number(m.slope_error), csv_number(m.young),
        csv_number(m.young_error), csv_number(m.poisson), csv_number(m.poisson_error),
        csv_number(m.peak_unbalanced));
  }
  write_text_file_atomically(o.sweep.out_dir + "/tradeoff.csv", csv);

  fmt::print("\ntradeoff: {} against the reference {} = {} (errors after t = {:.4g} s)\n", axis.key,
             axis.key, axis.values[ref], t_from);
  fmt::print("{:>16} {:>10} {:>9} {:>8} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9}\n",
             "value", "status", "wall (s)", "speed-up", "p-steps/s", "axial L2", "axial max",
             "radial L2", "s err", "E err", "nu err", "peak UFR");
  for (const MemberRow& m : rows)
    fmt::print("{:>16} {:>10} {:>9} {:>8} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9}\n",
               m.value, m.status, num(m.wall, "{:.1f}"), num(m.speed_up), num(m.pps, "{:.3g}"),
               pct(m.axial.relative_l2), pct(m.axial.relative_max), pct(m.radial.relative_l2),
               pct(m.slope_error), pct(m.young_error), pct(m.poisson_error),
               num(m.peak_unbalanced));
  fmt::print("tradeoff: {}/tradeoff.csv\n", o.sweep.out_dir);
  return worst;
}

}  // namespace dem
