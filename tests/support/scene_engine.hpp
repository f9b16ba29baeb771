// Test helper (header-only): an engine of a few balls placed by hand, built from a Scene the
// way a run builds it (engine_settings, scene_walls), and the main stage run on it with every
// history record kept. For the particle-level checks of tests/verification and
// tests/robustness (scenes cannot place balls yet).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/engine.hpp"
#include "protocol/scene_setup.hpp"
#include "protocol/stage_runner.hpp"
#include "scene/scene.hpp"

namespace dem::test {

// A scene with the given contact-level ball stiffness, no damping, no gravity, no walls.
inline Scene ball_scene(double radius, double kn, double ks) {
  Scene s;
  s.material.radius = radius;
  s.material.kn = kn;
  s.material.ks = ks;
  s.material.friction = 0.0;
  s.contact.stiffness = "contact";
  s.motion.local_damping = 0.0;
  s.run.history_every = 100;
  return s;
}

inline WallSettings platen_settings(const std::string& name, Vec3d point, Vec3d normal,
                                    double radius, double kn) {
  WallSettings w;
  w.name = name;
  w.type = "platen";
  w.point = point;
  w.normal = normal;
  w.radius = radius;
  w.kn = kn;
  return w;
}

inline std::unique_ptr<Engine> scene_engine(const Scene& scene, const BallInput& balls) {
  return std::make_unique<Engine>(engine_settings(scene, Backend::Serial), balls,
                                  scene_walls(scene));
}

// Every record of a main stage: the measurements and the engine step they were taken at.
struct StageRecords {
  std::vector<Measurements> m;
  std::vector<std::int64_t> step;
};

inline MainStageReport run_stage(Engine& engine, const Scene& scene, StageRecords& out,
                                 const StageHook& hook = {}) {
  MainStageReport report;
  run_main_stage(
      engine, scene,
      [&](Engine& e, const Measurements& m, double) -> std::optional<double> {
        out.m.push_back(m);
        out.step.push_back(e.step_count());
        return std::nullopt;
      },
      report, nullptr, hook);
  return report;
}

}  // namespace dem::test
