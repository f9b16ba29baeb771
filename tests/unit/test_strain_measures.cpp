// Radial strain gauges and the strain measures of SPEC 8: gauges under an imposed affine
// deformation, regression on synthetic linear data, moduli, mean-field bulk modulus and the
// triaxial stresses (Eq. 5.2, 5.13-5.18, 6.2, 7.1-7.2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "measure/radial_gauge.hpp"
#include "measure/strain_measures.hpp"
#include "pack/rng.hpp"

namespace dem {
namespace {

struct Sample {
  CylinderSample cyl{0.3e-3, -0.2e-3, 1.0e-3, 31.0e-3, 7.5e-3};  // H 30 mm, R 7.5 mm
  std::vector<Vec3> x;
  std::vector<double> r;
};

// Random ball centres inside the cylinder (overlaps do not matter to the gauges).
Sample random_sample(int n, std::uint64_t seed) {
  Sample s;
  Rng rng(seed);
  while (static_cast<int>(s.x.size()) < n) {
    const double rad = rng.uniform(0.8e-3, 0.95e-3);
    const double dx = rng.uniform(-1, 1) * (s.cyl.radius - rad),
                 dy = rng.uniform(-1, 1) * (s.cyl.radius - rad);
    if (std::hypot(dx, dy) > s.cyl.radius - rad) continue;
    s.x.push_back({s.cyl.axis_x + dx, s.cyl.axis_y + dy,
                   rng.uniform(s.cyl.z_bottom + rad, s.cyl.z_top - rad)});
    s.r.push_back(rad);
  }
  return s;
}

std::vector<Vec3> affine(const Sample& s, double e11, double e33) {
  std::vector<Vec3> y = s.x;
  for (Vec3& p : y) {
    p[0] = s.cyl.axis_x + (p[0] - s.cyl.axis_x) * (1 + e11);
    p[1] = s.cyl.axis_y + (p[1] - s.cyl.axis_y) * (1 + e11);
    p[2] = s.cyl.z_bottom + (p[2] - s.cyl.z_bottom) * (1 + e33);
  }
  return y;
}

TEST(RadialGauges, AffineDeformationGivesTheImposedStrain) {
  const Sample s = random_sample(3000, 7);
  for (const bool wall : {true, false}) {
    GaugeOptions opt;
    if (wall) {
      opt.wall_radius = s.cyl.radius;
      opt.touch_tolerance = 0.05e-3;  // the random balls only come near the wall
    }
    const RadialGauges g(s.x, s.r, s.cyl, opt);
    // The expected choice (header): band |z - mid| <= 0.4 H; touching the wall, or radial
    // distance > outermost extent in the band - one mean diameter of the band's balls.
    const double mid = 0.5 * (s.cyl.z_bottom + s.cyl.z_top);
    auto rho = [&](int k) {
      return std::hypot(s.x[k][0] - s.cyl.axis_x, s.x[k][1] - s.cyl.axis_y);
    };
    std::vector<int> band;
    double outer = 0, mean_r = 0;
    for (int k = 0; k < static_cast<int>(s.x.size()); ++k)
      if (std::abs(s.x[k][2] - mid) <= 0.4 * s.cyl.height()) {
        band.push_back(k);
        outer = std::max(outer, rho(k) + s.r[k]);
        mean_r += s.r[k];
      }
    mean_r /= static_cast<double>(band.size());
    std::vector<int> expected;
    for (int k : band)
      if (wall ? rho(k) + s.r[k] >= s.cyl.radius - 0.05e-3 : rho(k) > outer - 2 * mean_r)
        expected.push_back(k);
    EXPECT_EQ(g.balls(), expected);
    ASSERT_GT(g.balls().size(), 10u);
    for (std::size_t k = 0; k < g.balls().size(); ++k)
      EXPECT_DOUBLE_EQ(g.initial_distance()[k], rho(g.balls()[k]));
    for (const auto& [e11, e33] : {std::pair{1.3e-3, -4.1e-3}, std::pair{-2e-4, 5e-3}}) {
      const auto y = affine(s, e11, e33);
      for (double e : g.strains(y)) EXPECT_NEAR(e, e11, 1e-12);
      EXPECT_NEAR(g.strain(y), e11, 1e-12);
    }
    EXPECT_EQ(g.strain(s.x), 0.0);
  }
}

// A gauge ball without contacts has left the specimen: it is not in the mean.
TEST(RadialGauges, GaugesThatLostAllTheirContactsAreLeftOut) {
  const Sample s = random_sample(3000, 7);
  const RadialGauges g(s.x, s.r, s.cyl);
  const auto y0 = affine(s, 1e-3, -2e-3);
  std::vector<Vec3> y = y0;
  const int escaped = g.balls().front();
  y[escaped][0] += 0.1;  // 100 mm away
  std::vector<int> contacts(s.x.size(), 3);
  EXPECT_GT(g.strain(y), 1e-3 + 1e-2);  // the plain mean is dominated by it
  contacts[escaped] = 0;
  EXPECT_NEAR(g.strain(y, &contacts), 1e-3, 1e-12);
  EXPECT_NEAR(g.strain(y0, &contacts), 1e-3, 1e-12);
}

// The count of gauges in contact flags the rows where the radial strain no longer measures
// the sample (SPEC 11): every gauge out of contact reads e11 = 0.
TEST(RadialGauges, CountsTheGaugesStillInContact) {
  const Sample s = random_sample(3000, 7);
  const RadialGauges g(s.x, s.r, s.cyl);
  const int n = static_cast<int>(g.balls().size());
  ASSERT_GT(n, 2);
  std::vector<int> contacts(s.x.size(), 2);
  EXPECT_EQ(g.in_contact(contacts), n);
  contacts[g.balls()[0]] = 0;
  contacts[g.balls()[1]] = 0;
  EXPECT_EQ(g.in_contact(contacts), n - 2);
  for (int b : g.balls()) contacts[b] = 0;
  EXPECT_EQ(g.in_contact(contacts), 0);
  EXPECT_EQ(g.strain(affine(s, 1e-3, -2e-3), &contacts), 0.0);
}

TEST(RadialGauges, BandFollowsGaugeThickness) {
  const Sample s = random_sample(3000, 11);
  GaugeOptions thin;
  thin.thickness = 0.1;
  const RadialGauges a(s.x, s.r, s.cyl, thin), b(s.x, s.r, s.cyl);
  EXPECT_LT(a.balls().size(), b.balls().size());
  const double mid = 0.5 * (s.cyl.z_bottom + s.cyl.z_top);
  for (int k : a.balls()) EXPECT_LE(std::abs(s.x[k][2] - mid), 0.05 * s.cyl.height());
  GaugeOptions none;
  none.wall_radius = 2 * s.cyl.radius;  // nothing touches this wall
  EXPECT_THROW(RadialGauges(s.x, s.r, s.cyl, none), std::runtime_error);
}

TEST(StrainMeasures, Invariants) {
  EXPECT_NEAR(axial_strain(9.9e-3, 10e-3), -0.01, 1e-15);
  const double e11 = 1e-3, e33 = -4e-3;
  EXPECT_DOUBLE_EQ(volumetric_strain(e11, e33), -2e-3);
  EXPECT_NEAR(distortional_strain(e11, e33), 2.0 / 3.0 * (e33 - e11), 1e-18);
}

TEST(StrainMeasures, FitRecoversExactLine) {
  std::vector<double> x, y;
  for (int k = 0; k < 20; ++k) {
    x.push_back(1e-4 * k - 3e-4);
    y.push_back(3.5 * x.back() - 2.0);
  }
  const LinearFit f = fit_line(x, y);
  EXPECT_NEAR(f.slope, 3.5, 1e-12);
  EXPECT_NEAR(f.intercept, -2.0, 1e-12);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_EQ(f.points, 20);
  // Noisy data: R^2 below 1, slope still close.
  for (std::size_t k = 0; k < y.size(); ++k) y[k] += (k % 2 ? 1 : -1) * 1e-5;
  EXPECT_LT(fit_line(x, y).r2, 1.0);
  EXPECT_THROW(fit_line({1.0}, {2.0}), std::invalid_argument);
  EXPECT_THROW(fit_line({1.0, 1.0}, {2.0, 3.0}), std::invalid_argument);
}

TEST(StrainMeasures, DilationGradientInWindow) {
  // Synthetic compression path: H = s |E| + c for |E| in [1e-3, 4e-3], another slope outside.
  std::vector<double> e11, e33;
  for (int k = 0; k <= 60; ++k) {
    const double absE = 1e-4 * k;
    const double h = absE < 1e-3 ? -0.5 * absE : absE <= 4e-3 ? 0.3 * absE - 8e-4 : 0.9 * absE;
    const double E = -absE;  // compression: distortional strain negative
    e33.push_back(E + h / 3.0);
    e11.push_back((h - e33.back()) / 2.0);
  }
  const LinearFit s = dilation_gradient(e11, e33, 1e-3, 4e-3 + 1e-12);
  EXPECT_NEAR(s.slope, 0.3, 1e-9);
  EXPECT_NEAR(s.intercept, -8e-4, 1e-12);
  EXPECT_EQ(s.points, 31);
}

TEST(StrainMeasures, ElasticModuliFromLinearData) {
  const double young = 250e6, nu = 0.22;
  std::vector<double> e33, e11, s33;
  for (int k = 0; k <= 25; ++k) {
    e33.push_back(-2e-5 * k);                // compression, extension positive
    e11.push_back(-nu * e33.back());         // lateral expansion
    s33.push_back(-young * e33.back() + 5);  // compression positive, small offset
  }
  const ElasticModuli m = elastic_moduli(e33, e11, s33);
  EXPECT_NEAR(m.young, young, 1e-9 * young);
  EXPECT_NEAR(m.poisson, nu, 1e-12);
  EXPECT_NEAR(m.bulk, young / (3 * (1 - 2 * nu)), 1e-9 * young);
  EXPECT_NEAR(m.shear, young / (2 * (1 + nu)), 1e-9 * young);  // G = E / (2 (1 + nu))
  EXPECT_NEAR(m.stress_fit.r2, 1.0, 1e-12);
  EXPECT_NEAR(m.radial_fit.r2, 1.0, 1e-12);
}

TEST(StrainMeasures, MeanFieldBulkModulus) {
  // n = 0.36, C = 6, R = 0.885 mm, kn = 20 MN/m: (100 - 36) 6 kn / (600 pi R) = 4.60380e9 Pa.
  const double k = mean_field_bulk_modulus(0.36, 6.0, 0.885e-3, 20e6);
  EXPECT_NEAR(k, 64.0 * 6.0 * 20e6 / (600.0 * std::numbers::pi * 0.885e-3), 1e-6);
  EXPECT_NEAR(k, 4.6038e9, 0.0001e9);
}

TEST(StrainMeasures, TriaxialStresses) {
  const TriaxialStress t = triaxial_stresses(100.0, 2e-4, 50e3);
  EXPECT_DOUBLE_EQ(t.deviator, 5e5);
  EXPECT_DOUBLE_EQ(t.s33, 5.5e5);
  EXPECT_DOUBLE_EQ(t.s11, 50e3);
  EXPECT_NEAR(t.mean, 50e3 + 5e5 / 3.0, 1e-9);
  EXPECT_NEAR(t.ratio, (50e3 + 5e5 / 3.0) / 5e5, 1e-15);
  EXPECT_NEAR(triaxial_stresses(100.0, 2e-4, 0.0).ratio, 1.0 / 3.0, 1e-15);  // uniaxial
}

}  // namespace
}  // namespace dem
