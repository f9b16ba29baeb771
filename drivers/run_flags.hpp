// `dem run` flags for checkpoints and restarts (--checkpoint-every, --resume) and the
// SIGINT/SIGTERM handler that asks a run to stop with a checkpoint (src/run/run_scene.hpp).
#pragma once

#include <charconv>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "run/resume_scene_check.hpp"
#include "run/run_scene.hpp"

namespace dem::driver {

struct CheckpointEvery {
  std::int64_t steps = 0;
  double seconds = 0;
};

// "" (never), "N" (main-stage steps) or "Ns" (wall seconds), N > 0.
inline CheckpointEvery parse_checkpoint_every(const std::string& text) {
  CheckpointEvery every;
  if (text.empty()) return every;
  static const std::regex steps("^[0-9]+$"), seconds("^([0-9]+(\\.[0-9]*)?)s$");
  std::smatch m;
  if (std::regex_match(text, steps)) {
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), every.steps);
    if (ec != std::errc() || end != text.data() + text.size())
      throw std::invalid_argument("--checkpoint-every: " + text +
                                  " steps is out of range (at most " + std::to_string(INT64_MAX) +
                                  ")");
  }
  if (std::regex_match(text, m, seconds)) every.seconds = std::stod(m[1].str());
  if (every.steps <= 0 && !(every.seconds > 0))
    throw std::invalid_argument(
        "--checkpoint-every: expected a positive step count (e.g. 5000) "
        "or wall seconds with an s (e.g. 600s), got '" +
        text + "'");
  return every;
}

// A resumed run takes its scene and output directory from RUN_DIR; of the scene only the
// stopping keys may change (to extend a finished run).
inline void check_resume_flags(const std::string& dir, const std::string& scene,
                               const std::string& specimen, const std::string& out,
                               const std::vector<std::string>& overrides) {
  if (!scene.empty())
    throw std::invalid_argument("--resume " + dir + ": give no scene file (the run's own " + dir +
                                "/scene.toml is used)");
  if (!specimen.empty()) throw std::invalid_argument("--resume and --specimen exclude each other");
  if (!std::filesystem::exists(dir + "/checkpoint.h5") ||
      !std::filesystem::exists(dir + "/scene.toml"))
    throw std::invalid_argument("--resume " + dir +
                                ": no checkpoint.h5 and scene.toml there (a run writes them with "
                                "--checkpoint-every, or when stopped by SIGINT / SIGTERM)");
  if (!out.empty() && out != dir)
    throw std::invalid_argument("--resume " + dir + " writes into " + dir + ", not --out " + out);
  for (const std::string& o : overrides) {
    const std::string key = o.substr(0, o.find('='));
    if (!resume_may_extend(key))
      throw std::invalid_argument("--resume: --set " + key +
                                  " is not allowed; only run.steps, run.time and "
                                  "run.max_axial_strain may change when a run goes on");
  }
}

// During the main stage: remember the signal (the run stops with a checkpoint). Before it
// there is nothing to checkpoint, and a preparation can take an hour: end the process now,
// with the signal's default action (async-signal-safe: signal, raise). The first stop signal
// of the main stage names the message and the exit status (128 + it); later ones, while the
// run stops or after it, are ignored (a SIGTERM after a SIGINT killed the process as it wrote
// the summary: exit 143 under a "SIGINT" message, issue 34.11).
inline void on_stop_signal(int signal) {
  int none = 0;
  if (stop_deferred().load() || stop_request().load() != 0) {
    stop_request().compare_exchange_strong(none, signal);
    return;
  }
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

inline void catch_stop_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

}  // namespace dem::driver
