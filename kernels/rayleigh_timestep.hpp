// Critical timestep of a Hertz-Mindlin scene (docs/contact-hertz-mindlin.md): the smallest
// Rayleigh time of the balls, dt_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766)
// (kernels/contact/hertz_mindlin.hpp, rayleigh_time), with rho = m / (4/3 pi R^3) the
// ball's density as the engine holds it (density scaling included, SPEC 4). Its own file
// beside kernels/timestep.hpp (the mass-spring estimate of the linear and Burgers laws).
#pragma once

#include "kernels/contact/hertz_mindlin.hpp"
#include "kernels/particles.hpp"
#include "kernels/timestep.hpp"

namespace dem {

template <class Exec>
CriticalStep rayleigh_timestep(const Exec& exec, const ParticleViews& p, double shear_modulus,
                               double poisson) {
  const MinAt best = parallel_min_at(
      exec, p.n, KOKKOS_LAMBDA(const int b) {
        const double r = p.radius(b);
        const double rho = p.mass(b) / (4.0 / 3.0 * 3.141592653589793 * r * r * r);
        return rayleigh_time(r, rho, shear_modulus, poisson);
      });
  return {best.value, best.index};
}

}  // namespace dem
