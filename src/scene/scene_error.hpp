// SceneError: every problem found while loading a scene (ARCHITECTURE.md, Host side: each
// error names the file, the key path and what was expected). what() reads
//   configs/x.toml: material.friction: expected a number >= 0, got -0.3
// and, for TOML syntax errors, carries the position: `configs/x.toml:12:7: ...`.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace dem {

struct SceneError : std::runtime_error {
  SceneError(std::string file, std::string key, std::string expected, std::string got = {},
             int line = 0, int column = 0)
      : std::runtime_error(compose(file, key, expected, got, line, column)),
        file(std::move(file)),
        key(std::move(key)),
        expected(std::move(expected)),
        got(std::move(got)),
        line(line),
        column(column) {}

  std::string file;      // scene file path or source name ("<embedded default>")
  std::string key;       // dotted key path, e.g. "wall[1].kn"; empty for file-level errors
  std::string expected;  // what a valid value looks like, e.g. "a number >= 0"
  std::string got;       // what was found, e.g. "-0.3"; may be empty
  int line = 0;          // 1-based position of a syntax error (0: not known)
  int column = 0;

 private:
  static std::string compose(const std::string& file, const std::string& key,
                             const std::string& expected, const std::string& got, int line,
                             int column) {
    // Appends only: GCC 12 warns falsely (-Wrestrict) on chained std::string operator+.
    std::string text = file;
    if (line > 0)
      text.append(":").append(std::to_string(line)).append(":").append(std::to_string(column));
    text.append(": ");
    if (!key.empty()) text.append(key).append(": ");
    text.append("expected ").append(expected);
    if (!got.empty()) text.append(", got ").append(got);
    return text;
  }
};

}  // namespace dem
