// Mass properties of clump templates (src/clump/clump_template.hpp) against closed forms
// and against an independent voxel integration done here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "clump/clump_template.hpp"

namespace dem {
namespace {

constexpr double kPi = std::numbers::pi;

// Midpoint voxel integration of the union: volume, centroid, inertia about the centroid.
UnionMoments voxel_moments(const ClumpTemplate& t, int n) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const ClumpMember& b : t.members)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b.offset[a] - b.radius);
      hi[a] = std::max(hi[a], b.offset[a] + b.radius);
    }
  const double h[3] = {(hi[0] - lo[0]) / n, (hi[1] - lo[1]) / n, (hi[2] - lo[2]) / n};
  const double dv = h[0] * h[1] * h[2];
  double v = 0, s[3] = {0, 0, 0}, m[3][3] = {};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double p[3] = {lo[0] + (i + 0.5) * h[0], lo[1] + (j + 0.5) * h[1],
                             lo[2] + (k + 0.5) * h[2]};
        bool inside = false;
        for (const ClumpMember& b : t.members) {
          const double d2 = (p[0] - b.offset[0]) * (p[0] - b.offset[0]) +
                            (p[1] - b.offset[1]) * (p[1] - b.offset[1]) +
                            (p[2] - b.offset[2]) * (p[2] - b.offset[2]);
          if (d2 < b.radius * b.radius) inside = true;
        }
        if (!inside) continue;
        v += dv;
        for (int a = 0; a < 3; ++a) {
          s[a] += dv * p[a];
          for (int c = 0; c < 3; ++c) m[a][c] += dv * p[a] * p[c];
        }
      }
  UnionMoments u;
  u.volume = v;
  for (int a = 0; a < 3; ++a) u.centroid[a] = s[a] / v;
  double c[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) c[a][b] = m[a][b] - v * u.centroid[a] * u.centroid[b];
  const double tr = c[0][0] + c[1][1] + c[2][2];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) u.inertia[a][b] = (a == b ? tr : 0.0) - c[a][b];
  return u;
}

double largest_inertia(const UnionMoments& u) {
  double x = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) x = std::max(x, std::abs(u.inertia[a][b]));
  return x;
}

void expect_matches_voxels(const ClumpTemplate& t, const UnionMoments& got) {
  const UnionMoments ref = voxel_moments(t, 360);
  EXPECT_NEAR(got.volume / ref.volume, 1.0, 1e-3);
  const double size = std::cbrt(ref.volume);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(got.centroid[a], ref.centroid[a], 1e-3 * size) << a;
  const double scale = largest_inertia(ref);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(got.inertia[a][b], ref.inertia[a][b], 1e-3 * scale) << a << b;
}

TEST(ClumpTemplate, SingleBallIsTheSphere) {
  const double R = 1.5e-3, rho = 2630;
  const MassProperties p = mass_properties({{{R, {1e-3, -2e-3, 0.5e-3}}}}, rho);
  const double m = rho * 4 * kPi * R * R * R / 3;
  EXPECT_NEAR(p.mass / m, 1.0, 1e-12);
  EXPECT_NEAR(p.centroid[1], -2e-3, 1e-15);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(p.principal[a] / (0.4 * m * R * R), 1.0, 1e-12);
  EXPECT_TRUE(p.exact);
}

// Two overlapping members, tilted so that every tensor component is non-zero: the lens
// formula against voxels, within 0.1 %.
TEST(ClumpTemplate, TwoBallInertiaMatchesVoxelIntegration) {
  const ClumpTemplate t{{{1.0, {0.1, -0.2, 0.05}}, {0.667, {0.1 + 0.6, -0.2 + 0.5, 0.05 + 0.62}}}};
  const UnionMoments u = union_moments(t);
  EXPECT_TRUE(u.exact);
  expect_matches_voxels(t, u);
  // Overlap counted once: less than the two balls' volumes, more than the larger one.
  EXPECT_LT(u.volume, 4 * kPi / 3 * (1 + std::pow(0.667, 3)));
  EXPECT_GT(u.volume, 4 * kPi / 3);
}

// Three mutually overlapping members take the quadrature path.
TEST(ClumpTemplate, ThreeMutuallyOverlappingMembersUseTheQuadrature) {
  const ClumpTemplate t{{{1.0, {0, 0, 0}}, {0.8, {1.1, 0.2, 0.1}}, {0.7, {0.5, 0.9, -0.3}}}};
  const UnionMoments u = union_moments(t);
  EXPECT_FALSE(u.exact);
  expect_matches_voxels(t, u);
}

// A chain A-B-C with A and C apart has no triple overlap: exact, and as the voxels say.
TEST(ClumpTemplate, ChainOfThreeIsExact) {
  const ClumpTemplate t{{{1.0, {0, 0, 0}}, {0.8, {1.5, 0, 0}}, {0.9, {3.0, 0.3, 0}}}};
  const UnionMoments u = union_moments(t);
  EXPECT_TRUE(u.exact);
  expect_matches_voxels(t, u);
}

// C1's clump: diameter ratio 2/3, the small centre on the large surface, volume of the
// sphere it replaces, centroid at the origin.
TEST(ClumpTemplate, TwoBallClumpOfC1) {
  const double Req = 0.94e-3;
  const ClumpTemplate t = two_ball_clump(Req, 2.0 / 3.0);
  ASSERT_EQ(t.members.size(), 2u);
  const ClumpMember &large = t.members[0], &small = t.members[1];
  EXPECT_NEAR(small.radius / large.radius, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(small.offset[2] - large.offset[2], large.radius, 1e-15);
  const UnionMoments u = union_moments(t);
  EXPECT_NEAR(u.volume / (4 * kPi * Req * Req * Req / 3), 1.0, 1e-12);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(u.centroid[a], 0.0, 1e-15);
  const MassProperties p = mass_properties(t, 2630);
  // Axisymmetric about z: the smallest principal moment is about z, the other two equal.
  EXPECT_NEAR(std::abs(p.axes[2][0]), 1.0, 1e-9);
  EXPECT_NEAR(p.principal[1] / p.principal[2], 1.0, 1e-9);
  EXPECT_LT(p.principal[0], p.principal[1]);
}

TEST(ClumpTemplate, PrincipalAxesDiagonaliseTheTensor) {
  const ClumpTemplate t{{{1.0, {0.1, -0.2, 0.05}}, {0.6, {0.7, 0.3, 0.67}}}};
  const MassProperties p = mass_properties(t, 1000);
  // Right-handed, and I a_k = lambda_k a_k.
  const auto col = [&](int k) { return ClumpVec{p.axes[0][k], p.axes[1][k], p.axes[2][k]}; };
  const ClumpVec a = col(0), b = col(1), c = col(2);
  const ClumpVec axb{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(axb[i], c[i], 1e-12);
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) {
      double Ia = 0;
      for (int j = 0; j < 3; ++j) Ia += p.inertia[i][j] * p.axes[j][k];
      EXPECT_NEAR(Ia, p.principal[k] * p.axes[i][k], 1e-9 * p.principal[2]);
    }
  EXPECT_THROW(mass_properties({{{-1.0, {0, 0, 0}}}}, 1000), std::invalid_argument);
}

}  // namespace
}  // namespace dem
