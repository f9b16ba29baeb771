// Strain invariants, fits and moduli of SPEC 8 (study Eq. 5.2, 5.13-5.16, 5.18, 6.2, 7.1-7.2).
// Strains are EXTENSION POSITIVE (Eq. 5.18): e33 axial, e11 radial. Stresses are
// COMPRESSION POSITIVE, as the wall stresses and Eq. 7.1-7.2.
#pragma once

#include <vector>

namespace dem {

// Axial strain from the platen gap (SPEC 8): (gap - gap0) / gap0.
double axial_strain(double gap, double gap0);
// Eq. 5.18: volumetric H = 2 e11 + e33, distortional E = e33 - H/3 = 2/3 (e33 - e11).
double volumetric_strain(double e11, double e33);
double distortional_strain(double e11, double e33);

// Least-squares line y = slope x + intercept; r2 = coefficient of determination (1 when
// every point is on the line; 1 also when y is constant and fitted exactly).
struct LinearFit {
  double slope = 0, intercept = 0, r2 = 0;
  int points = 0;
};
// Throws std::invalid_argument for fewer than 2 points or a constant x.
LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

// Dilation gradient s = dH/d|E| (Eq. 6.2) by least squares over the samples with
// |E| in [abs_E_min, abs_E_max]; s < 0 contraction, s > 0 dilation.
LinearFit dilation_gradient(const std::vector<double>& e11, const std::vector<double>& e33,
                            double abs_E_min, double abs_E_max);

// Elastic moduli from linear fits of a loading record (SPEC 8):
//   young   E  = d(axial stress)/d(axial strain), taken as -d sigma33/d e33 so that E > 0 for
//               sigma33 compression positive and e33 extension positive;
//   poisson nu = -d e11 / d e33;
//   bulk    K  = E / (3 (1 - 2 nu)) (Eq. 5.2);  shear G = 3 K (1 - 2 nu) / (2 (1 + nu)) (5.16).
struct ElasticModuli {
  double young = 0, poisson = 0, bulk = 0, shear = 0;  // Pa, -, Pa, Pa
  LinearFit stress_fit, radial_fit;                    // sigma33(e33), e11(e33)
};
ElasticModuli elastic_moduli(const std::vector<double>& e33, const std::vector<double>& e11,
                             const std::vector<double>& sigma33);
double bulk_modulus(double young, double poisson);  // Eq. 5.2
double shear_modulus(double bulk, double poisson);  // Eq. 5.16

// Mean-field bulk modulus of an isotropic pack (Eq. 5.13-5.15): K = 2 Ns C R^2 kn / 9 with
// Ns = (1 - n) / (4/3 pi R^3) balls per volume, i.e. (100 - Vv) C kn / (600 pi R).
// porosity n (-), coordination C (-), radius R (m), contact normal stiffness kn (N/m).
double mean_field_bulk_modulus(double porosity, double coordination, double radius, double kn);

// Triaxial stresses (Eq. 7.1-7.2) from the deviator load Q (N) on the platen area A (m^2) and
// the confining pressure P (Pa): S33 = Q/A + P, S11 = S22 = P, Sm = P + Q/(3A), q = Q/A,
// eta = Sm / q (uniaxial, P = 0: eta = 1/3).
struct TriaxialStress {
  double s33 = 0, s11 = 0, mean = 0, deviator = 0, ratio = 0;
};
TriaxialStress triaxial_stresses(double deviator_load, double area, double confining);

}  // namespace dem
