// Strain invariants, fits and moduli (SPEC 8); equations are cited in the header.
#include "measure/strain_measures.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dem {

double axial_strain(double gap, double gap0) { return (gap - gap0) / gap0; }
double volumetric_strain(double e11, double e33) { return 2.0 * e11 + e33; }
double distortional_strain(double e11, double e33) {
  return e33 - volumetric_strain(e11, e33) / 3.0;
}

LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("fit_line: x and y sizes differ");
  if (x.size() < 2) throw std::invalid_argument("fit_line: fewer than 2 points");
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0, syy = 0;  // centred sums: no cancellation of large means
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double dx = x[k] - mx, dy = y[k] - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (!(sxx > 0)) throw std::invalid_argument("fit_line: x is constant");
  LinearFit f;
  f.points = static_cast<int>(x.size());
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double sse = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double res = y[k] - (f.slope * x[k] + f.intercept);
    sse += res * res;
  }
  f.r2 = syy > 0 ? 1.0 - sse / syy : 1.0;
  return f;
}

LinearFit dilation_gradient(const std::vector<double>& e11, const std::vector<double>& e33,
                            double abs_E_min, double abs_E_max) {
  if (e11.size() != e33.size()) throw std::invalid_argument("dilation_gradient: sizes differ");
  std::vector<double> ex, hy;
  for (std::size_t k = 0; k < e11.size(); ++k) {
    const double E = std::abs(distortional_strain(e11[k], e33[k]));
    if (E >= abs_E_min && E <= abs_E_max) {
      ex.push_back(E);
      hy.push_back(volumetric_strain(e11[k], e33[k]));
    }
  }
  return fit_line(ex, hy);
}

double bulk_modulus(double young, double poisson) { return young / (3.0 * (1.0 - 2.0 * poisson)); }
double shear_modulus(double bulk, double poisson) {
  return 3.0 * bulk * (1.0 - 2.0 * poisson) / (2.0 * (1.0 + poisson));
}

ElasticModuli elastic_moduli(const std::vector<double>& e33, const std::vector<double>& e11,
                             const std::vector<double>& sigma33) {
  ElasticModuli m;
  m.stress_fit = fit_line(e33, sigma33);
  m.radial_fit = fit_line(e33, e11);
  m.young = -m.stress_fit.slope;
  m.poisson = -m.radial_fit.slope;
  m.bulk = bulk_modulus(m.young, m.poisson);
  m.shear = shear_modulus(m.bulk, m.poisson);
  return m;
}

double mean_field_bulk_modulus(double porosity, double coordination, double radius, double kn) {
  const double ns = (1.0 - porosity) / (4.0 / 3.0 * std::numbers::pi * radius * radius * radius);
  return 2.0 * ns * coordination * radius * radius * kn / 9.0;
}

TriaxialStress triaxial_stresses(double deviator_load, double area, double confining) {
  TriaxialStress s;
  s.deviator = deviator_load / area;
  s.s33 = s.deviator + confining;
  s.s11 = confining;
  s.mean = confining + deviator_load / (3.0 * area);
  s.ratio = s.deviator != 0 ? s.mean / s.deviator : 0.0;
  return s;
}

}  // namespace dem
