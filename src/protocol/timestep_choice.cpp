#include "protocol/timestep_choice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace dem {

TimestepChoice choose_timestep(Engine& engine, const TimestepSettings& settings, bool conservative,
                               const StepHorizon& ahead) {
  CriticalStep crit = engine.critical_timestep(conservative);
  if (ahead.unbounded || ahead.steps > 0) {
    // The walls only lower the estimate: the step without them bounds the horizon's length.
    // 1e6 s stands for "the whole stage" (finite, so 0 x horizon stays 0 in the kernel).
    constexpr double kLongest = 1e6;
    const double dt0 = settings.fixed > 0 ? settings.fixed : settings.safety * crit.t_crit;
    double horizon = kLongest;
    if (!ahead.unbounded && ahead.steps > 0)
      horizon = std::min(horizon, static_cast<double>(ahead.steps) * dt0);
    crit = engine.critical_timestep(conservative, horizon);
  }
  TimestepChoice c;
  c.t_crit = crit.t_crit;
  c.limiting_ball = crit.ball;
  const bool rayleigh = std::holds_alternative<HertzMindlinLaw>(engine.ball_law());
  const std::string basis =
      rayleigh       ? "min over balls of the Rayleigh time pi R sqrt(rho/G) / (0.1631 nu + 0.8766)"
      : conservative ? "min over balls of sqrt(m/k) assuming 12 contacts per ball (pack growth)"
                     : "min over balls of sqrt(m/k_tran), sqrt(I/k_rot) over current contacts and "
                       "the walls within reach until the next estimate";
  if (settings.fixed > 0) {
    c.dt = settings.fixed;
    c.method = fmt::format("fixed timestep.fixed = {:.6g} s; critical estimate {:.6g} s ({})",
                           settings.fixed, c.t_crit, basis);
    if (c.dt > c.t_crit)
      throw std::invalid_argument(fmt::format(
          "timestep.fixed = {:.6g} s exceeds the critical timestep {:.6g} s ({}); lower "
          "timestep.fixed or raise material.density_scale",
          c.dt, c.t_crit, basis));
  } else {
    c.dt = settings.safety * c.t_crit;
    c.method = fmt::format("timestep.safety {} x critical {:.6g} s ({})", settings.safety, c.t_crit,
                           basis);
  }
  c.safety = c.dt / c.t_crit;
  engine.set_timestep(c.dt);
  return c;
}

}  // namespace dem
