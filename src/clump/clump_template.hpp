// Clump templates (SPEC 2): a rigid body made of overlapping member balls, given by member
// radii and offsets. Its mass properties are those of the union of the members (overlaps
// counted once, uniform density): exact by inclusion-exclusion with sphere-sphere lenses
// when no three members overlap pairwise, else by a converged quadrature (exact along z
// over the union of the members' chords, a refined midpoint rule in x and y).
#pragma once

#include <array>
#include <vector>

namespace dem {

using ClumpVec = std::array<double, 3>;
using ClumpMat = std::array<std::array<double, 3>, 3>;

struct ClumpMember {
  double radius = 0;         // m
  ClumpVec offset{0, 0, 0};  // m, from the template origin
};

struct ClumpTemplate {
  std::vector<ClumpMember> members;
};

// Volume, centre of volume and second moments of the union of the members.
struct UnionMoments {
  double volume = 0;           // m^3
  ClumpVec centroid{0, 0, 0};  // m, in template coordinates
  ClumpMat inertia{};          // m^5, inertia tensor per unit density about the centroid
  bool exact = false;          // inclusion-exclusion (true) or quadrature (false)
};
UnionMoments union_moments(const ClumpTemplate& t);

struct MassProperties {
  double mass = 0;              // kg
  double volume = 0;            // m^3
  ClumpVec centroid{0, 0, 0};   // m, template coordinates
  ClumpMat inertia{};           // kg m^2 about the centroid, template axes
  ClumpVec principal{0, 0, 0};  // kg m^2, principal moments, ascending
  ClumpMat axes{};              // columns: principal axes in template coordinates (right-handed)
  bool exact = false;
};
MassProperties mass_properties(const ClumpTemplate& t, double density);

// The two-ball clump of experiment C1: small / large diameter `ratio` (2/3), the small
// centre on the large ball's surface, scaled so that the clump volume is that of a sphere
// of radius `equivalent_radius`; origin at the centroid, members along z.
ClumpTemplate two_ball_clump(double equivalent_radius, double ratio);

}  // namespace dem
