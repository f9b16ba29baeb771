#include "protocol/protocol_registry.hpp"

#include <stdexcept>

#include "protocol/compress_protocol.hpp"
#include "protocol/cycle_protocol.hpp"

namespace dem {

const std::vector<ProtocolEntry>& protocol_registry() {
  static const std::vector<ProtocolEntry> entries = {
      {"compress",
       "walls and box move as prescribed (velocities, strain rate, removal) or follow their "
       "servo stresses: compression, uniaxial and triaxial creep",
       &CompressProtocol::make},
      {"cycle", "every boundary held where it is: relaxation or settling under fixed walls",
       &CycleProtocol::make},
  };
  return entries;
}

std::unique_ptr<Protocol> make_protocol(const Scene& scene, Engine& engine) {
  std::string names;
  for (const ProtocolEntry& e : protocol_registry()) {
    if (e.name == scene.run.protocol) return e.make(scene, engine);
    names += (names.empty() ? "" : ", ") + e.name;
  }
  throw std::invalid_argument(scene.source + ": run.protocol = \"" + scene.run.protocol +
                              "\" is not a protocol (expected one of " + names + ")");
}

}  // namespace dem
