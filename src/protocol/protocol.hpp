// A main-stage protocol (issue 35): what a laboratory test does to the specimen while the
// stage runner (protocol/stage_runner.hpp) cycles the engine. The runner owns the chunks of
// steps, the guards, the history records, the checkpoint hooks, the timestep updates and
// the stop rules every test shares (run.steps, run.time, run.max_axial_strain, runaway
// creep, platen collapse); a protocol sets the boundaries going, controls them between
// chunks and holds its own checkpointable state. run.protocol chooses it
// (protocol/protocol_registry.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/engine.hpp"

namespace dem {

// A protocol's state between chunks that the engine's checkpoint does not hold, as values in
// an order the protocol fixes (checkpoint dataset stage/protocol_state).
using ProtocolState = std::vector<double>;

class Protocol {
 public:
  virtual ~Protocol() = default;
  // A fresh stage, before its timestep is chosen (the choice sees the walls' speeds).
  virtual void begin(Engine& engine) = 0;
  // A resumed stage (the engine restored from the checkpoint): the state state() gave there.
  virtual void restore(const ProtocolState& state) = 0;
  // A fresh stage at its step 0, before its first record.
  virtual void first_control(Engine& engine) = 0;
  // Steps from `done` (the stage's steps so far) to the next control; INT64_MAX: none.
  virtual std::int64_t steps_to_control(std::int64_t done) const = 0;
  // After every chunk of steps, the stage at `done` steps.
  virtual void control(Engine& engine, std::int64_t done) = 0;
  // Whether the test's load is on: the runaway-creep window opens at the first record where it is.
  virtual bool load_on(Engine& engine) const = 0;
  // Relative stress error of the controlled walls at the last control (0 without any).
  virtual double control_error() const = 0;
  virtual ProtocolState state() const = 0;
};

}  // namespace dem
