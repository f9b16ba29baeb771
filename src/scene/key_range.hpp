// Range: the interval a real scene key must lie in (docs/scene-reference.md "allowed"), with
// its wording for error messages (text) and for the key tables (allowed). Host-only.
#pragma once

#include <cmath>
#include <limits>
#include <string>

namespace dem::scene_detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// A closed or open interval of finite numbers.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  bool infinity_ok = false;  // +inf accepted (e.g. an unbreakable bond)

  bool contains(double v) const {
    if (infinity_ok && v == kInf) return true;
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const;     // "a number >= 0": the "expected ..." of an error
  std::string allowed() const;  // ">= 0": the "allowed" column of the key tables
};
inline constexpr Range kFinite{};
inline constexpr Range kPositive{0.0, kInf, true, false};
inline constexpr Range kNonNegative{0.0, kInf, false, false};
inline constexpr Range kNonNegativeOrInf{0.0, kInf, false, false, true};
inline constexpr Range kUnitClosed{0.0, 1.0, false, false};    // [0, 1]
inline constexpr Range kUnitBelowOne{0.0, 1.0, false, true};   // [0, 1)
inline constexpr Range kUnitOpen{0.0, 1.0, true, true};        // (0, 1)
inline constexpr Range kUnitAboveZero{0.0, 1.0, true, false};  // (0, 1]
inline constexpr Range kPoisson{0.0, 0.5, false, true};        // [0, 0.5)

}  // namespace dem::scene_detail
