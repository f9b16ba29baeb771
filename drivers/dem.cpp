// The `dem` command line: parses arguments and calls the library (src/). Exit status:
// 0 success, 2 bad input (scene file, flag), 3 run stopped by a numerical instability,
// 130 / 143 run interrupted by SIGINT / SIGTERM (checkpoint written once the main stage has
// begun; before it the signal ends the process), 1 any other failure.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <optional>

#include "drivers/plot_tool.hpp"
#include "drivers/precision_exec.hpp"
#include "drivers/run_flags.hpp"
#include "run/process.hpp"
#include "run/run_scene.hpp"
#include "run/sweep.hpp"
#include "run/tradeoff.hpp"
#include "scene/load_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_reference.hpp"
#include "scene/show_scene.hpp"

namespace {

dem::Scene load(const std::string& path, const std::vector<std::string>& overrides) {
  return path.empty() ? dem::load_default_scene(overrides) : dem::load_scene_file(path, overrides);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"asphalt-dem: discrete element engine for bituminous materials"};
  app.require_subcommand(1);
  int threads = 0;
  // Kokkos' OpenMP backend holds a fixed pool of kMaxHostThreads thread slots (above it the
  // process crashes in Kokkos::initialize): refused here with the bound in the message.
  const CLI::Range kThreadRange(0, dem::kMaxHostThreads);
  app.add_option("--threads", threads,
                 "threads of the OpenMP backend (default: OMP_NUM_THREADS or all cores)")
      ->check(kThreadRange);

  auto* cmd_info = app.add_subcommand("info", "engine and Kokkos versions, backends, threads");
  cmd_info->add_option("--threads", threads, "threads of the OpenMP backend")->check(kThreadRange);
  std::string scene_path, out_dir, backend;
  std::vector<std::string> overrides;
  auto* cmd_run =
      app.add_subcommand("run", "run a scene (the embedded default scene without SCENE)");
  cmd_run->add_option("scene", scene_path, "scene file (TOML)")->check(CLI::ExistingFile);
  cmd_run->add_option("--out", out_dir, "output directory (default: runs/<run.name>)");
  cmd_run->add_option("--set", overrides, "override a scene key: key.path=value (repeatable)");
  cmd_run->add_option("--backend", backend, "serial | openmp | cuda (overrides run.backend)");
  cmd_run->add_option("--threads", threads, "threads of the OpenMP backend")->check(kThreadRange);
  std::string specimen;
  cmd_run
      ->add_option("--specimen", specimen,
                   "start from a prepared specimen (DIR/specimen.h5 of `dem prepare`)")
      ->check(CLI::ExistingFile);
  bool allow_large = false;
  cmd_run->add_flag("--allow-large", allow_large,
                    "run a scene whose memory estimate exceeds the available memory");
  std::string checkpoint_every, resume_dir;
  cmd_run->add_option("--checkpoint-every", checkpoint_every,
                      "write OUT/checkpoint.h5 every N main-stage steps (N) or wall seconds (Ns)");
  cmd_run
      ->add_option(
          "--resume", resume_dir,
          "go on with the run in RUN_DIR from its checkpoint.h5 (scene: RUN_DIR/scene.toml; "
          "--set may change run.steps, run.time, run.max_axial_strain)")
      ->check(CLI::ExistingDirectory);
  auto* cmd_prepare = app.add_subcommand(
      "prepare", "pack and prepare a specimen (SPEC 7) and write DIR/specimen.h5");
  cmd_prepare->add_option("scene", scene_path, "scene file (TOML)")->check(CLI::ExistingFile);
  cmd_prepare->add_option("--out", out_dir, "output directory (default: runs/<run.name>-specimen)");
  cmd_prepare->add_option("--set", overrides, "override a scene key: key.path=value (repeatable)");
  cmd_prepare->add_option("--backend", backend, "serial | openmp | cuda (overrides run.backend)");
  cmd_prepare->add_option("--threads", threads, "threads of the OpenMP backend")
      ->check(kThreadRange);
  cmd_prepare->add_flag("--allow-large", allow_large,
                        "prepare a scene whose memory estimate exceeds the available memory");
  std::vector<std::string> varies;
  auto* cmd_sweep = app.add_subcommand(
      "sweep", "run the Cartesian product of --vary values (one specimen where possible)");
  cmd_sweep->add_option("scene", scene_path, "scene file (TOML; default: the embedded scene)")
      ->check(CLI::ExistingFile);
  cmd_sweep->add_option("--vary", varies, "key.path=v1,v2,... (repeatable: Cartesian product)")
      ->required();
  cmd_sweep->add_option("--out", out_dir, "sweep directory (default: runs/<run.name>-sweep)");
  cmd_sweep->add_option("--set", overrides, "override a scene key for every member");
  cmd_sweep->add_option("--threads", threads, "threads of the OpenMP backend")->check(kThreadRange);
  cmd_sweep->add_flag("--allow-large", allow_large, "run members above the memory estimate");
  std::string tradeoff_vary, tradeoff_reference;
  double transient = -1;
  auto* cmd_tradeoff = app.add_subcommand(
      "tradeoff", "speed against accuracy: one --vary key, errors against the reference member");
  cmd_tradeoff->add_option("scene", scene_path, "scene file (TOML; default: the embedded scene)")
      ->check(CLI::ExistingFile);
  cmd_tradeoff->add_option("--vary", tradeoff_vary, "key.path=v1,v2,... (one key)")->required();
  cmd_tradeoff->add_option("--reference", tradeoff_reference,
                           "the value taken as exact (default: the most accurate, by key)");
  cmd_tradeoff
      ->add_option("--transient", transient,
                   "s of main-stage time left out of the errors (default: 10 % of the "
                   "reference's simulated time)")
      ->check(CLI::NonNegativeNumber);
  cmd_tradeoff->add_option("--out", out_dir, "directory (default: runs/<run.name>-tradeoff)");
  cmd_tradeoff->add_option("--set", overrides, "override a scene key for every member");
  cmd_tradeoff->add_option("--threads", threads, "threads of the OpenMP backend")
      ->check(kThreadRange);
  cmd_tradeoff->add_flag("--allow-large", allow_large, "run members above the memory estimate");
  auto* cmd_check = app.add_subcommand("check", "validate a scene file and exit");
  cmd_check->add_option("scene", scene_path, "scene file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd_check->add_option("--set", overrides, "override a scene key: key.path=value");
  std::string plot_dir, plot_out;
  auto* cmd_plot = app.add_subcommand(
      "plot", "PNG figures of a run directory (tools/dem_plot.py; default RUN_DIR/plots)");
  cmd_plot->add_option("run_dir", plot_dir, "output directory of `dem run`")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd_plot->add_option("--out", plot_out, "folder for the PNGs (default: RUN_DIR/plots)");
  std::string report_dir;
  auto* cmd_report = app.add_subcommand(
      "report", "RUN_DIR/report.md: run figures, scene, reports, results and plots");
  cmd_report->add_option("run_dir", report_dir, "output directory of `dem run`")
      ->required()
      ->check(CLI::ExistingDirectory);
  auto* cmd_show = app.add_subcommand("show", "print the resolved scene with defaults and units");
  cmd_show->add_option("scene", scene_path, "scene file (TOML; default: the embedded scene)")
      ->check(CLI::ExistingFile);
  auto* show_set = cmd_show->add_option("--set", overrides, "override a scene key: key.path=value");
  bool show_keys = false;
  cmd_show
      ->add_flag("--keys", show_keys,
                 "print the key tables of every scene table instead (markdown, as in "
                 "docs/scene-reference.md)")
      ->excludes(show_set)
      ->excludes("scene");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*cmd_plot) return dem::driver::run_plot_tool(plot_dir, plot_out);
    if (*cmd_report) return dem::driver::run_report_tool(report_dir);
    if (*cmd_check) {
      const dem::Scene scene = load(scene_path, overrides);
      fmt::print("{}: ok ({} walls)\n", scene.source, scene.walls.size());
      return 0;
    }
    if (*cmd_show && show_keys) {
      for (const dem::SceneKeyTable& t : dem::scene_key_tables())
        fmt::print("<!-- keys: {} -->\n{}<!-- /keys -->\n\n", t.id, t.markdown);
      return 0;
    }
    if (*cmd_show) {
      fmt::print("{}", dem::show_scene(load(scene_path, overrides)));
      return 0;
    }
    // Validate the scene before Kokkos starts or any output directory is touched.
    std::optional<dem::Scene> scene;
    std::optional<dem::driver::CheckpointEvery> every;
    std::string wanted_precision;  // run.precision of the scene (sweeps: of the base scene)
    if (*cmd_run) every = dem::driver::parse_checkpoint_every(checkpoint_every);
    if (*cmd_run && !resume_dir.empty()) {
      dem::driver::check_resume_flags(resume_dir, scene_path, specimen, out_dir, overrides);
      scene_path = resume_dir + "/scene.toml";
      out_dir = resume_dir;
    }
    if (*cmd_run || *cmd_prepare) {
      if (!backend.empty()) overrides.push_back("run.backend=\"" + backend + "\"");
      scene = load(scene_path, overrides);
      dem::parse_backend(scene->run.backend);
      wanted_precision = scene->run.precision;
      if (*cmd_prepare || resume_dir.empty())
        dem::require_specimen_for_other_precision(*scene, *cmd_prepare ? "" : specimen);
    }
    std::optional<dem::SweepOptions> sweep;
    if (*cmd_sweep) {
      sweep.emplace();
      sweep->scene_path = scene_path;
      sweep->overrides = overrides;
      for (const std::string& v : varies) sweep->axes.push_back(dem::parse_vary(v));
      // Validates the base scene; every member is validated before the first run.
      const dem::Scene base = load(scene_path, overrides);
      sweep->out_dir = out_dir.empty() ? "runs/" + base.run.name + "-sweep" : out_dir;
      sweep->threads = threads;
      sweep->allow_large = allow_large;
      wanted_precision = base.run.precision;
    }
    std::optional<dem::TradeoffOptions> tradeoff;
    if (*cmd_tradeoff) {
      tradeoff.emplace();
      tradeoff->sweep.scene_path = scene_path;
      tradeoff->sweep.overrides = overrides;
      tradeoff->sweep.axes.push_back(dem::parse_vary(tradeoff_vary));
      if (!tradeoff_reference.empty()) tradeoff->reference = tradeoff_reference;
      tradeoff->transient = transient;
      dem::tradeoff_reference(*tradeoff);  // a bad --vary / --reference stops here
      const dem::Scene base = load(scene_path, overrides);
      tradeoff->sweep.out_dir = out_dir.empty() ? "runs/" + base.run.name + "-tradeoff" : out_dir;
      tradeoff->sweep.threads = threads;
      tradeoff->sweep.allow_large = allow_large;
      wanted_precision = base.run.precision;
    }
    if (dem::needs_other_precision(wanted_precision))
      dem::driver::exec_precision(wanted_precision, argv);
    dem::ProcessRuntime runtime(threads);
    if (*cmd_info) {
      fmt::print("{}", dem::engine_info());
      return 0;
    }
    if (tradeoff) {
      const int status = dem::run_tradeoff(*tradeoff);
      const std::string& dir = tradeoff->sweep.out_dir;
      const int overlay = dem::driver::run_python_tool("tradeoff", "dem_sweep_plot.py", {dir});
      const int plot = dem::driver::run_python_tool("tradeoff", "dem_tradeoff_plot.py", {dir});
      if (status == 0 && overlay != 0) return overlay;
      return status != 0 ? status : plot;
    }
    if (sweep) {
      const int status = dem::run_sweep(*sweep);
      if (status == 0) dem::driver::run_python_tool("sweep", "dem_sweep_plot.py", {sweep->out_dir});
      return status;
    }
    dem::RunOptions opt;
    if (*cmd_prepare) {
      opt.out_dir = out_dir.empty() ? "runs/" + scene->run.name + "-specimen" : out_dir;
      opt.allow_large = allow_large;
      dem::prepare_scene(*scene, opt);
      return 0;
    }
    opt.out_dir = out_dir.empty() ? "runs/" + scene->run.name : out_dir;
    opt.specimen = specimen;
    opt.resume = !resume_dir.empty();
    opt.allow_large = allow_large;
    opt.checkpoint_every_steps = every->steps;
    opt.checkpoint_every_seconds = every->seconds;
    dem::driver::catch_stop_signals();
    const dem::RunOutcome outcome = dem::run_scene(*scene, opt);
    if (outcome.exit_code != 0) std::fprintf(stderr, "dem: %s\n", outcome.message.c_str());
    fmt::print("output: {}/summary.json, {}/history.h5\n", opt.out_dir, opt.out_dir);
    return outcome.exit_code;
  } catch (const dem::SceneError& e) {
    std::fprintf(stderr, "dem: scene error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "dem: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem: error: %s\n", e.what());
    return 1;
  }
}
