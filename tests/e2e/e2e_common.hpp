// Shared helpers of the end-to-end tests of the `dem` command: scene paths, a scratch
// directory per test, scene text edits and a minimal reader for summary.json.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "support/run_dem.hpp"

// Tests that name the OpenMP backend skip in builds without it (the `serial` preset).
#ifdef DEM_BACKEND_OPENMP
#define DEM_REQUIRE_OPENMP() (void)0
#else
#define DEM_REQUIRE_OPENMP() GTEST_SKIP() << "this build has no OpenMP backend"
#endif

namespace dem::e2e {

namespace fs = std::filesystem;
using dem::test::DemResult;
using dem::test::EnvVar;
using dem::test::read_text_file;
using dem::test::write_text_file;

// Runs the `dem` under test. OpenMP threads sleep rather than spin while waiting
// (OMP_WAIT_POLICY=passive): on a busy 2-core machine spinning threads of concurrently running
// tests can slow a 0.2 s smoke run down to a minute. Results do not depend on the wait policy;
// `env` may override it.
inline DemResult run_dem(const std::vector<std::string>& args, std::vector<EnvVar> env = {},
                         const dem::test::WhileRunning& while_running = {}) {
  env.insert(env.begin(), EnvVar{"OMP_WAIT_POLICY", "passive"});
  return dem::test::run_dem(args, env, while_running);
}

inline fs::path configs_dir() { return fs::path(DEM_CONFIGS_DIR); }
inline std::string compress_smoke() {
  return (configs_dir() / "smoke" / "compress_small.toml").string();
}
inline std::string periodic_smoke() {
  return (configs_dir() / "smoke" / "periodic_small.toml").string();
}
inline std::string burgers_smoke() {
  return (configs_dir() / "smoke" / "burgers_bonded_small.toml").string();
}

// A fresh empty directory for the running test: <DEM_TEST_TMP>/e2e/<Suite>.<Test>.
inline fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  return dem::test::fresh_dir("e2e", name);
}

// `text` with the first occurrence of `from` replaced by `to`; fails the test (returns the
// text unchanged) when `from` is absent, so a scene edit never silently does nothing.
inline std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not found in the scene text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Minimal summary.json reading: the text right after the first `"key":`.
inline std::optional<std::string> json_raw(const std::string& json, const std::string& key) {
  const std::string needle = "\"" + key + "\":";
  const auto at = json.find(needle);
  if (at == std::string::npos) return std::nullopt;
  auto begin = json.find_first_not_of(" \t\n", at + needle.size());
  if (begin == std::string::npos) return std::nullopt;
  if (json[begin] == '"') {
    const auto end = json.find('"', begin + 1);
    return json.substr(begin + 1, end - begin - 1);
  }
  const auto end = json.find_first_of(",}\n", begin);
  return json.substr(begin, end - begin);
}

inline bool json_has_key(const std::string& json, const std::string& key) {
  return json_raw(json, key).has_value();
}

// The number after the first `"key":` (NaN when absent or not a number).
inline double json_number(const std::string& json, const std::string& key) {
  const auto raw = json_raw(json, key);
  if (!raw) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(raw->c_str(), &end);
  return end == raw->c_str() ? std::nan("") : v;
}

inline std::string json_string(const std::string& json, const std::string& key) {
  return json_raw(json, key).value_or("<absent>");
}

// The JSON text from the first `"key":` on, so that later lookups stay inside that member.
inline std::string member(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  EXPECT_NE(at, std::string::npos) << key << " missing";
  return at == std::string::npos ? std::string() : json.substr(at);
}

}  // namespace dem::e2e
