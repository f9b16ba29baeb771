// Measurement sphere (SPEC 8, Eq. 4.2-4.4): closed-form volumes, the boundary-crossing lens
// quadrature against independent integrations, porosity of a cubic lattice, coordination,
// stress sign and the two sample spheres.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "measure/measurement_sphere.hpp"

namespace dem {
namespace {

constexpr double kPi = std::numbers::pi;

struct Ball {
  Vec3 c;
  double r;
};

// Independent volume of (union of balls) ∩ S: a midpoint grid in (x, z) with, at each point,
// the exact length along y of the union of the balls' chords intersected with S's chord.
// Converges like h^1.5 to h^2.5 (square-root edges); n = 3000 is within about 5e-6 of a
// boundary lens' volume and 3e-7 of the lattice volumes below.
double chord_integral(const std::vector<Ball>& balls, const Ball& s, int n) {
  const double lo_x = s.c[0] - s.r, lo_z = s.c[2] - s.r, h = 2.0 * s.r / n;
  double v = 0;
  std::vector<std::pair<double, double>> iv;
  for (int a = 0; a < n; ++a) {
    const double x = lo_x + (a + 0.5) * h;
    for (int b = 0; b < n; ++b) {
      const double z = lo_z + (b + 0.5) * h;
      const double ws = s.r * s.r - (x - s.c[0]) * (x - s.c[0]) - (z - s.c[2]) * (z - s.c[2]);
      if (ws <= 0) continue;
      const double slo = s.c[1] - std::sqrt(ws), shi = s.c[1] + std::sqrt(ws);
      iv.clear();
      for (const Ball& k : balls) {
        const double w = k.r * k.r - (x - k.c[0]) * (x - k.c[0]) - (z - k.c[2]) * (z - k.c[2]);
        if (w <= 0) continue;
        const double l = std::max(slo, k.c[1] - std::sqrt(w)),
                     u = std::min(shi, k.c[1] + std::sqrt(w));
        if (u > l) iv.push_back({l, u});
      }
      std::sort(iv.begin(), iv.end());
      double len = 0, end = -1e300;
      for (const auto& [l, u] : iv) {
        if (u <= end) continue;
        len += u - std::max(l, end);
        end = u;
      }
      v += len;
    }
  }
  return v * h * h;
}

// Exact integral of pi min(q_k(t)) where q_k = r_k^2 - (t - a_k)^2 share the -t^2 term, so
// pairwise crossings are roots of linear functions: the triple intersection of three balls
// whose centres lie on one line (the measurement sphere centred on the lens axis).
double on_axis_exact(const double a[3], const double r[3]) {
  double lo = -1e300, hi = 1e300;
  for (int k = 0; k < 3; ++k) {
    lo = std::max(lo, a[k] - r[k]);
    hi = std::min(hi, a[k] + r[k]);
  }
  if (lo >= hi) return 0.0;
  std::vector<double> cuts{lo, hi};
  for (int k = 0; k < 3; ++k)
    for (int m = k + 1; m < 3; ++m)
      if (a[k] != a[m]) {  // r_k^2 - (t-a_k)^2 = r_m^2 - (t-a_m)^2, linear in t
        const double t =
            (r[m] * r[m] - r[k] * r[k] + a[k] * a[k] - a[m] * a[m]) / (2.0 * (a[k] - a[m]));
        if (t > lo && t < hi) cuts.push_back(t);
      }
  std::sort(cuts.begin(), cuts.end());
  double v = 0;
  for (std::size_t s = 0; s + 1 < cuts.size(); ++s) {
    const double mid = 0.5 * (cuts[s] + cuts[s + 1]);
    int k = 0;
    for (int m = 1; m < 3; ++m)
      if (r[m] * r[m] - (mid - a[m]) * (mid - a[m]) < r[k] * r[k] - (mid - a[k]) * (mid - a[k]))
        k = m;
    auto prim = [&](double t) { return (r[k] * r[k]) * t - std::pow(t - a[k], 3) / 3.0; };
    v += kPi * (prim(cuts[s + 1]) - prim(cuts[s]));
  }
  return v;
}

TEST(MeasurementSphere, ClosedFormVolumesAndAreas) {
  EXPECT_EQ(sphere_intersection_volume(1.0, 1.0, 2.0), 0.0);
  EXPECT_NEAR(sphere_intersection_volume(0.5, 2.0, 1.0), 4.0 / 3.0 * kPi * 0.125, 1e-15);
  // Equal balls: pi (4r + d)(2r - d)^2 / 12.
  const double r = 1.3, d = 1.7;
  EXPECT_NEAR(sphere_intersection_volume(r, r, d),
              kPi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0, 1e-14);
  // Equal discs whose centres are one radius apart: (2 pi / 3 - sqrt 3 / 2) a^2.
  EXPECT_NEAR(circle_intersection_area(2.0, 2.0, 2.0), (2 * kPi / 3 - std::sqrt(3.0) / 2) * 4.0,
              1e-14);
  EXPECT_NEAR(circle_intersection_area(1.0, 3.0, 0.5), kPi, 1e-15);
  EXPECT_EQ(circle_intersection_area(1.0, 1.0, 2.5), 0.0);
}

TEST(MeasurementSphere, LensCutOnItsAxisMatchesExactIntegral) {
  // Balls at t = 0 (r 1) and t = 1.5 (r 0.8); S centred on the axis, crossing the lens.
  const double ri = 1.0, rj = 0.8, dij = 1.5;
  const Vec3 u{1 / std::sqrt(3.0), -1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};  // any direction
  const Vec3 o{0.1, 0.2, -0.3};
  auto at = [&](double t) { return Vec3{o[0] + t * u[0], o[1] + t * u[1], o[2] + t * u[2]}; };
  const double lens = sphere_intersection_volume(ri, rj, dij);
  for (double tc : {-0.4, 0.2, 0.6, 0.85, 1.0, 1.4, 1.9})
    for (double rs : {0.3, 0.7, 1.2}) {
      const double a[3] = {0.0, dij, tc}, rr[3] = {ri, rj, rs};
      const double exact = on_axis_exact(a, rr);
      const double v = triple_intersection_volume(at(0), ri, at(dij), rj, at(tc), rs);
      EXPECT_NEAR(v, exact, 1e-12 * lens) << "tc " << tc << " R " << rs;
    }
}

TEST(MeasurementSphere, LensCutOffAxisMatchesChordIntegration) {
  // S's centre off the lens axis so the slices are partially overlapping discs.
  const Ball bi{{0.0, 0.0, 0.0}, 1.0}, bj{{1.6, 0.3, -0.2}, 0.9};
  const double lens = sphere_intersection_volume(1.0, 0.9, std::hypot(1.6, 0.3, 0.2));
  for (const Ball& s :
       {Ball{{0.9, 0.9, 0.4}, 1.0}, Ball{{0.5, -0.6, 0.2}, 0.8}, Ball{{2.0, 0.1, 0.3}, 1.3}}) {
    const double v = triple_intersection_volume(bi.c, bi.r, bj.c, bj.r, s.c, s.r);
    // The chord integral of the union minus the two single-ball parts gives the triple part.
    const double u = chord_integral({bi, bj}, s, 3000);
    const double single =
        sphere_intersection_volume(bi.r, s.r, std::hypot(s.c[0], s.c[1], s.c[2])) +
        sphere_intersection_volume(bj.r, s.r, std::hypot(s.c[0] - 1.6, s.c[1] - 0.3, s.c[2] + 0.2));
    EXPECT_GT(v, 0.01 * lens);
    EXPECT_LT(v, 0.99 * lens);
    // Stated tolerance: the chord grid's own accuracy (relative to the lens volume).
    EXPECT_NEAR(v, single - u, 2e-5 * lens);
  }
}

std::vector<Vec3> cubic_lattice(double spacing, Vec3 o) {
  std::vector<Vec3> x;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c)
        x.push_back({o[0] + a * spacing, o[1] + b * spacing, o[2] + c * spacing});
  return x;
}

TEST(MeasurementSphere, PorosityOfALatticeWhollyInside) {
  // 27 balls of radius 1, spacing 1.9 (overlap 0.1 < (2 - sqrt 3) R): 54 lenses.
  const Vec3 o{0.3, -0.1, 0.2};
  const auto x = cubic_lattice(1.9, o);
  const std::vector<double> r(x.size(), 1.0);
  const MeasurementSphere s(o, 5.0);
  const double balls = 27 * 4.0 / 3.0 * kPi - 54 * sphere_intersection_volume(1, 1, 1.9);
  const double n = 1.0 - balls / (4.0 / 3.0 * kPi * 125.0);
  EXPECT_NEAR(s.porosity(x, r), n, 1e-12 * n);
  EXPECT_NEAR(s.solid_fraction(x, r), 1.0 - n, 1e-12);
}

TEST(MeasurementSphere, PorosityOfALatticeCutBySphere) {
  // S of radius 2.3 centred between lattice points cuts balls and boundary-crossing lenses.
  const auto x = cubic_lattice(1.9, {0, 0, 0});
  const std::vector<double> r(x.size(), 1.0);
  std::vector<Ball> balls;
  for (const Vec3& p : x) balls.push_back({p, 1.0});
  for (const Ball& s : {Ball{{0.2, 0.4, 0.5}, 2.3}, Ball{{0.95, 0.95, 0.0}, 1.6}}) {
    const MeasurementSphere m(s.c, s.r);
    const double v = m.ball_volume(x, r);
    const double ref = chord_integral(balls, s, 3000);
    EXPECT_NEAR(v, ref, 1e-6 * ref);  // stated tolerance: the chord grid's accuracy
    // The centre test (whole balls for centres inside) is far off: the cut matters.
    double centre_test = 0;
    for (const Vec3& p : x)
      if (std::hypot(p[0] - s.c[0], p[1] - s.c[1], p[2] - s.c[2]) < s.r)
        centre_test += 4.0 / 3.0 * kPi;
    EXPECT_GT(std::abs(centre_test - ref), 1e-2 * ref);
  }
}

TEST(MeasurementSphere, PeriodicImagesGiveTheSameVolume) {
  const auto x = cubic_lattice(1.9, {5, 5, 5});
  const std::vector<double> r(x.size(), 1.0);
  const MeasurementSphere open({5.4, 5.3, 4.8}, 2.2);
  std::vector<Vec3> shifted = x;
  for (Vec3& p : shifted) p[0] += p[0] > 5.5 ? -12.0 : 0.0;  // wrap through a 12 m box
  const MeasurementSphere wrapped({5.4, 5.3, 4.8}, 2.2, {12.0, 0, 0});
  EXPECT_NEAR(wrapped.ball_volume(shifted, r), open.ball_volume(x, r), 1e-12);
}

ContactRecord record(int i, int j, Vec3 f, double overlap) {
  ContactRecord c{};  // members set by name: the record may grow
  c.i = c.gi = i;
  c.j = c.gj = j;
  c.force = f;
  c.overlap = overlap;
  return c;
}

TEST(MeasurementSphere, CoordinationCountsContactsOfBallsInside) {
  const std::vector<Vec3> x{{0, 0, 0}, {1.9, 0, 0}, {0, 1.9, 0}, {5, 0, 0}, {6.9, 0, 0}};
  const std::vector<ContactRecord> c{record(0, 1, {}, 0.1), record(0, 2, {}, 0.1),
                                     record(1, 3, {}, -0.1), record(3, 4, {}, 0.1)};
  const MeasurementSphere s({0.5, 0.5, 0}, 2.5);  // balls 0, 1, 2 inside: 2 + 2 + 1 contacts
  EXPECT_DOUBLE_EQ(s.coordination(x, c), 5.0 / 3.0);
  EXPECT_EQ(MeasurementSphere({20, 0, 0}, 1.0).coordination(x, c), 0.0);
}

TEST(MeasurementSphere, StressIsCompressionPositive) {
  // Two balls along z, overlap 0.1, repulsive force on j (+z) of 10 N, a shear part along x.
  const std::vector<Vec3> x{{0, 0, 0}, {0, 0, 1.9}};
  const std::vector<double> r{1.0, 1.0};
  const std::vector<ContactRecord> c{record(0, 1, {2.0, 0, 10.0}, 0.1)};
  const MeasurementSphere s({0, 0, 0.95}, 1.5);
  const Tensor3 sig = s.stress(x, r, c);
  const double v = s.volume();
  EXPECT_NEAR(sig[2][2], 10.0 * 1.9 / v, 1e-15);
  EXPECT_NEAR(sig[0][2], 2.0 * 1.9 / v, 1e-15);
  EXPECT_EQ(sig[2][0], 0.0);
  EXPECT_EQ(sig[0][0], 0.0);
  // The contact point (z = 0.95) outside the sphere: no contribution.
  const Tensor3 none = MeasurementSphere({0, 0, 4.0}, 1.5).stress(x, r, c);
  EXPECT_EQ(none[2][2], 0.0);
  const SphereMeasurement m = s.measure(x, r, c);
  EXPECT_EQ(m.contacts_inside, 1);
  EXPECT_EQ(m.balls_inside, 2);
  EXPECT_DOUBLE_EQ(m.coordination, 1.0);
  EXPECT_DOUBLE_EQ(m.porosity + m.solid_fraction, 1.0);
}

TEST(MeasurementSphere, SampleSpheresAtQuarterHeights) {
  const CylinderSample cyl{0.1, -0.2, 1.0, 5.0, 1.0};  // H = 4, R = 1 (H:D = 2:1)
  const auto sp = sample_spheres(cyl);
  EXPECT_DOUBLE_EQ(sp[0].centre()[2], 2.0);
  EXPECT_DOUBLE_EQ(sp[1].centre()[2], 4.0);
  EXPECT_DOUBLE_EQ(sp[0].centre()[0], 0.1);
  EXPECT_DOUBLE_EQ(sp[1].centre()[1], -0.2);
  EXPECT_DOUBLE_EQ(sp[0].radius(), 0.8);
  EXPECT_DOUBLE_EQ(sample_spheres({0, 0, 0, 2.0, 1.0}, 0.9)[1].radius(), 0.5);  // capped at H/4
}

}  // namespace
}  // namespace dem
