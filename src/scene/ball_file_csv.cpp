// CSV ball files (docs/ball-files.md): a header line naming the columns, then one ball per
// line. Required columns x, y, z, radius; optional vx, vy, vz and wx, wy, wz (each group
// all or none, default 0) and fixed (0/1 or false/true, default 0). Blank lines and lines
// starting with '#' are skipped. Numbers are parsed whole (std::from_chars): "1.5m" is an
// error, not 1.5.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/ball_file.hpp"
#include "scene/scene_error.hpp"

namespace dem {

namespace {

constexpr std::array<std::string_view, 11> kColumns = {"x",  "y",  "z",  "radius", "vx",   "vy",
                                                       "vz", "wx", "wy", "wz",     "fixed"};
constexpr int kFixed = 10;

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

std::optional<double> parse_number(std::string_view s) {
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string quoted(std::string_view s) { return fmt::format("\"{}\"", s); }

}  // namespace

std::vector<BallSettings> read_ball_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in.is_open()) throw SceneError(path, "", "a readable ball file", "no read permission");
  std::array<int, kColumns.size()> field{};  // field index of each column, -1: absent
  field.fill(-1);
  std::size_t width = 0;
  std::vector<BallSettings> balls;
  std::string raw;
  for (int line_no = 1; std::getline(in, raw); ++line_no) {
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = fmt::format("line {}", line_no);
    const std::vector<std::string_view> fields = split(line);
    if (width == 0) {  // the header
      for (std::size_t f = 0; f < fields.size(); ++f) {
        const auto it = std::find(kColumns.begin(), kColumns.end(), fields[f]);
        if (it == kColumns.end())
          throw SceneError(path, where + " (header)",
                           "column names from x, y, z, radius, vx, vy, vz, wx, wy, wz, fixed",
                           quoted(fields[f]));
        int& slot = field[static_cast<std::size_t>(it - kColumns.begin())];
        if (slot >= 0)
          throw SceneError(path, where + " (header)", "each column once",
                           quoted(fields[f]) + " twice");
        slot = static_cast<int>(f);
      }
      for (int c = 0; c < 4; ++c)
        if (field[c] < 0)
          throw SceneError(path, where + " (header)",
                           "the columns x, y, z and radius (docs/ball-files.md)",
                           fmt::format("no column {}", kColumns[c]));
      for (int g : {4, 7}) {
        const int given = (field[g] >= 0) + (field[g + 1] >= 0) + (field[g + 2] >= 0);
        if (given != 0 && given != 3)
          throw SceneError(path, where + " (header)",
                           fmt::format("all or none of {}, {}, {}", kColumns[g], kColumns[g + 1],
                                       kColumns[g + 2]),
                           fmt::format("{} of them", given));
      }
      width = fields.size();
      continue;
    }
    if (fields.size() != width)
      throw SceneError(path, where, fmt::format("{} comma-separated values (the header's)", width),
                       fmt::format("{}", fields.size()));
    std::array<double, kColumns.size()> value{};
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      if (field[c] < 0) continue;
      const std::string_view text = fields[static_cast<std::size_t>(field[c])];
      if (c == kFixed) {
        if (text == "0" || text == "false") continue;
        if (text == "1" || text == "true") {
          value[c] = 1;
          continue;
        }
        throw SceneError(path, where + ", fixed", "0, 1, false or true", quoted(text));
      }
      const std::optional<double> v = parse_number(text);
      if (!v)
        throw SceneError(path, fmt::format("{}, {}", where, kColumns[c]), "a number", quoted(text));
      value[c] = *v;
    }
    BallSettings b;
    b.position = {value[0], value[1], value[2]};
    b.radius = value[3];
    b.velocity = {value[4], value[5], value[6]};
    b.spin = {value[7], value[8], value[9]};
    b.fixed = value[kFixed] != 0;
    check_ball(path, where, b);
    balls.push_back(b);
  }
  if (width == 0) throw SceneError(path, "", "a header line naming the columns", "an empty file");
  return balls;
}

}  // namespace dem
