#include "protocol/timestep_choice.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace dem {

TimestepChoice choose_timestep(Engine& engine, const TimestepSettings& settings,
                               bool conservative) {
  const CriticalStep crit = engine.critical_timestep(conservative);
  TimestepChoice c;
  c.t_crit = crit.t_crit;
  c.limiting_ball = crit.ball;
  const bool rayleigh = std::holds_alternative<HertzMindlinLaw>(engine.ball_law());
  const std::string basis =
      rayleigh       ? "min over balls of the Rayleigh time pi R sqrt(rho/G) / (0.1631 nu + 0.8766)"
      : conservative ? "min over balls of sqrt(m/k) assuming 12 contacts per ball (pack growth)"
                     : "min over balls of sqrt(m/k_tran), sqrt(I/k_rot) over current contacts";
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
