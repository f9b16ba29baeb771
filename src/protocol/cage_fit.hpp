// The largest ball that fits in the cage of obstacles around a loose ball (SPEC 7 step 6):
// maximise m(x) = min_j c_j(x) over the centre x, with c_j the clearance (surface gap) to
// obstacle j. At the optimum the ball touches at least four obstacles whose contact normals
// enclose it (it is caged), so a rattler grown to that size at that place becomes part of
// the force network with no more overlap than asked for, instead of pushing its cage apart
// as a blind enlargement does.
#pragma once

#include <array>
#include <vector>

namespace dem {

using CageVec = std::array<double, 3>;

// An obstacle: a ball (centre, radius), a platen (point, inward unit normal) or a cylinder
// about the z axis through `point` (inward facing, radius).
struct CageObstacle {
  enum Kind { kBall, kPlaten, kCylinder } kind = kBall;
  CageVec point{0, 0, 0};
  CageVec normal{0, 0, 1};
  double radius = 0;
};

struct CageFit {
  CageVec centre{0, 0, 0};
  double radius = 0;   // largest radius at `centre` that overlaps no obstacle (m(centre))
  int touching = 0;    // obstacles within 1e-8 `scale` of that radius at the end
  bool caged = false;  // the touching normals enclose the centre (no ascent direction left)
};

// Surface clearance of a ball centred at x from obstacle o (its own radius not subtracted).
double cage_clearance(const CageObstacle& o, const CageVec& x);

// Local maximum of m(x) from `start` by steepest ascent along the min-norm element of the
// convex hull of the eps-active clearance gradients, eps shrinking to 1e-12 `scale`.
// `max_move` bounds the distance of the centre from `start`.
CageFit fit_in_cage(const std::vector<CageObstacle>& obstacles, const CageVec& start, double scale,
                    double max_move);

}  // namespace dem
