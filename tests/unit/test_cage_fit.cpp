// The largest ball in a cage of obstacles (protocol/cage_fit.hpp), against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "protocol/cage_fit.hpp"

namespace dem {
namespace {

// Eight balls of radius 0.9 at the corners of a cube of edge 2 centred at the origin.
std::vector<CageObstacle> cubic_cell() {
  std::vector<CageObstacle> cage;
  for (int i = 0; i < 8; ++i)
    cage.push_back({CageObstacle::kBall,
                    {(i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0},
                    {},
                    0.9});
  return cage;
}

// Four balls of radius a at the vertices of a regular tetrahedron of circumradius L centred
// at c: the largest ball inside has its centre at c and radius L - a.
TEST(CageFit, RegularTetrahedronCageIsFittedExactly) {
  const CageVec c{0.3, -0.2, 0.1};
  const double L = 2.0, a = 1.0, s = L / std::sqrt(3.0);
  std::vector<CageObstacle> cage;
  for (const CageVec v :
       {CageVec{s, s, s}, CageVec{s, -s, -s}, CageVec{-s, s, -s}, CageVec{-s, -s, s}})
    cage.push_back({CageObstacle::kBall, {c[0] + v[0], c[1] + v[1], c[2] + v[2]}, {}, a});
  const CageFit fit = fit_in_cage(cage, {c[0] + 0.2, c[1] - 0.1, c[2] + 0.05}, 0.5, 1.0);
  EXPECT_NEAR(fit.radius, L - a, 1e-9);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(fit.centre[k], c[k], 1e-8) << k;
  EXPECT_EQ(fit.touching, 4);
  EXPECT_TRUE(fit.caged);
}

// Between two platens 2h apart inside a cylinder of radius R: the largest ball has radius
// min(h, R), at mid-height (and on the axis when the cylinder is the limit).
TEST(CageFit, PlatensAndCylinderBoundTheFit) {
  const double h = 1.0;
  std::vector<CageObstacle> cage{
      {CageObstacle::kPlaten, {0, 0, 0}, {0, 0, 1}, 0},
      {CageObstacle::kPlaten, {0, 0, 2 * h}, {0, 0, -1}, 0},
      {CageObstacle::kCylinder, {0, 0, 0}, {0, 0, 1}, 3.0},
  };
  CageFit fit = fit_in_cage(cage, {0.5, 0.0, 0.3}, 0.5, 10.0);
  EXPECT_NEAR(fit.radius, h, 1e-9);
  EXPECT_NEAR(fit.centre[2], h, 1e-9);
  EXPECT_FALSE(fit.caged);  // free to slide sideways: two touching platens do not cage it
  cage[2].radius = 0.6;
  fit = fit_in_cage(cage, {0.1, 0.05, 0.8}, 0.5, 10.0);
  EXPECT_NEAR(fit.radius, 0.6, 1e-9);
  EXPECT_NEAR(std::hypot(fit.centre[0], fit.centre[1]), 0.0, 1e-8);
}

// A loose ball in a simple cubic cell moves to its centre, clearance sqrt(3) - 0.9,
// touching all eight corner balls.
TEST(CageFit, LooseBallMovesToTheCentreOfItsCell) {
  const std::vector<CageObstacle> cage = cubic_cell();
  const CageFit fit = fit_in_cage(cage, {0.3, 0.2, -0.25}, 0.5, 2.0);
  EXPECT_NEAR(fit.radius, std::sqrt(3.0) - 0.9, 1e-9);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(fit.centre[k], 0.0, 1e-8);
  EXPECT_EQ(fit.touching, 8);
  EXPECT_TRUE(fit.caged);
}

// max_move bounds the displacement of the centre, and the fit is never worse than the start.
TEST(CageFit, MaxMoveLimitsTheDisplacement) {
  const std::vector<CageObstacle> cage = cubic_cell();
  const CageVec start{0.6, 0.0, 0.0};
  double start_clearance = 1e300;
  for (const CageObstacle& o : cage)
    start_clearance = std::min(start_clearance, cage_clearance(o, start));
  const CageFit fit = fit_in_cage(cage, start, 0.5, 0.1);
  const double moved =
      std::hypot(fit.centre[0] - start[0], fit.centre[1] - start[1], fit.centre[2] - start[2]);
  EXPECT_LE(moved, 0.1 + 1e-12);
  EXPECT_GT(fit.radius, start_clearance);
  EXPECT_LT(fit.radius, std::sqrt(3.0) - 0.9);
}

}  // namespace
}  // namespace dem
