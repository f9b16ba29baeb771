// Protocol "cycle": the engine cycles with the boundaries held where the specimen has them:
// every wall at rest, the periodic box not deforming, no servo control. A prepared or
// loaded specimen then relaxes under fixed boundaries (the stress relaxation of its
// viscoelastic contacts) or settles; PFC's plain `cycle`. The scene reader refuses a scene
// that asks for boundary motion as well (src/scene/load_scene.cpp).
#pragma once

#include <memory>

#include "protocol/protocol.hpp"
#include "scene/scene.hpp"

namespace dem {

class CycleProtocol final : public Protocol {
 public:
  explicit CycleProtocol(Engine& engine);
  static std::unique_ptr<Protocol> make(const Scene&, Engine& engine) {
    return std::make_unique<CycleProtocol>(engine);
  }

  void begin(Engine& engine) override;
  void restore(const ProtocolState& state) override;
  void first_control(Engine&) override {}
  std::int64_t steps_to_control(std::int64_t) const override { return INT64_MAX; }
  void control(Engine&, std::int64_t) override {}
  bool load_on(Engine&) const override { return true; }  // whatever load the specimen holds
  double control_error() const override { return 0; }
  ProtocolState state() const override { return {}; }
};

}  // namespace dem
