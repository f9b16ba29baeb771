// Test helper: the rows of docs/verification.md. Every compared quantity is checked with
// its stated tolerance, printed (ctest -L verification -V), and, when DEM_VERIFICATION_OUT
// names a folder, appended to FOLDER/<test>.csv for tools/verification_report.py. A row
// with no closed form (expected NaN) is recorded for the figures, not asserted.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace dem::test {

struct Row {
  std::string test;      // e.g. "chung_ooi_4"
  std::string law;       // "hertz-mindlin" | "linear"
  std::string material;  // e.g. "aluminium oxide"
  double x;              // the swept input (its name in the test's docs entry)
  std::string quantity;  // e.g. "tangential velocity after, m/s"
  double measured;
  double expected;   // closed form; NaN: none (recorded only)
  double tolerance;  // absolute, in the quantity's unit
  std::string regime = "";
};

inline void record(const Row& r) {
  const bool asserted = !std::isnan(r.expected);
  std::printf("%s %s %s x=%.6g %s: measured %.8g, expected %.8g, tolerance %.3g %s\n",
              r.test.c_str(), r.law.c_str(), r.material.c_str(), r.x, r.quantity.c_str(),
              r.measured, r.expected, r.tolerance, r.regime.c_str());
  if (asserted) {
    EXPECT_NEAR(r.measured, r.expected, r.tolerance)
        << r.test << " " << r.law << " " << r.material << " x=" << r.x << " " << r.quantity;
  }
  const char* dir = std::getenv("DEM_VERIFICATION_OUT");
  if (dir == nullptr || *dir == '\0') return;
  const std::filesystem::path path = std::filesystem::path(dir) / (r.test + ".csv");
  const bool fresh = !std::filesystem::exists(path);
  std::ofstream out(path, std::ios::app);
  if (fresh) out << "test,law,material,x,quantity,measured,expected,tolerance,regime\n";
  char line[512];
  std::snprintf(line, sizeof line, "%s,%s,\"%s\",%.10g,\"%s\",%.10g,%.10g,%.4g,%s\n",
                r.test.c_str(), r.law.c_str(), r.material.c_str(), r.x, r.quantity.c_str(),
                r.measured, r.expected, r.tolerance, r.regime.c_str());
  out << line;
}

}  // namespace dem::test
