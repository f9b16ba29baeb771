#include "protocol/cycle_protocol.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace dem {

CycleProtocol::CycleProtocol(Engine& engine) { engine.set_strain_rate({0, 0, 0}); }

void CycleProtocol::begin(Engine& engine) {
  for (WallState& w : engine.walls()) {
    w.velocity = {0, 0, 0};
    w.radial_velocity = 0;
  }
}

void CycleProtocol::restore(const ProtocolState& state) {
  if (!state.empty())
    throw std::runtime_error(
        fmt::format("checkpoint: the cycle protocol has no state, the checkpoint holds {} values",
                    state.size()));
}

}  // namespace dem
