// Range wording (see key_range.hpp).
#include "scene/key_range.hpp"

#include <fmt/format.h>

namespace dem::scene_detail {

std::string Range::text() const {
  if (lo == -kInf && hi == kInf) return "a finite number";
  if (hi == kInf)
    return fmt::format("a number {} {}{}", lo_open ? ">" : ">=", lo, infinity_ok ? " or inf" : "");
  return fmt::format("a number in {}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
}

std::string Range::allowed() const {
  if (lo == -kInf && hi == kInf) return "finite";
  if (hi == kInf)
    return fmt::format("{} {}{}", lo_open ? ">" : ">=", lo, infinity_ok ? " or `inf`" : "");
  return fmt::format("{}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
}

}  // namespace dem::scene_detail
