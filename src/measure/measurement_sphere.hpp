// Measurement sphere (SPEC 8, study section 4.4): porosity with the exact ball volume inside
// the sphere (Eq. 4.2-4.3), coordination number (Eq. 4.4) and average stress tensor, all from
// host copies of the engine state (Engine::positions(), radii(), contacts()), so they do not
// depend on the backend.
#pragma once

#include <array>
#include <vector>

#include "engine/ball_contacts.hpp"

namespace dem {

using Vec3 = std::array<double, 3>;
using Tensor3 = std::array<std::array<double, 3>, 3>;  // [row a][column b]

// --- Exact geometry (closed forms) --------------------------------------------------------
// Volume of the intersection of two balls of radii r1, r2 whose centres are d apart.
double sphere_intersection_volume(double r1, double r2, double d);
// Area of the intersection of two discs of radii a, b whose centres are e apart.
double circle_intersection_area(double a, double b, double e);
// Volume of B_i ∩ B_j ∩ S (the overlap lens of balls i and j cut by the sphere S). Closed
// form when the lens is wholly inside or outside S (or one ball contains the other);
// otherwise the quadrature described in measurement_sphere.cpp (error ~1e-13 x lens volume).
double triple_intersection_volume(const Vec3& ci, double ri, const Vec3& cj, double rj,
                                  const Vec3& centre, double radius);

// Everything one sphere measures at once.
struct SphereMeasurement {
  double ball_volume = 0;     // m^3, ball volume inside the sphere (Eq. 4.2-4.3)
  double porosity = 0;        // -, 1 - ball_volume / sphere volume
  double solid_fraction = 0;  // -, 1 - porosity
  int balls_inside = 0;       // balls whose centres are inside (Eq. 4.4)
  double coordination = 0;    // contacts per ball whose centre is inside (Eq. 4.4)
  int contacts_inside = 0;    // contacts whose contact point is inside (the stress sum)
  Tensor3 stress{};           // Pa, COMPRESSION POSITIVE (see MeasurementSphere::stress)
};

class MeasurementSphere {
 public:
  // `period`: box lengths of periodic axes (0 = open axis); balls are then taken at their
  // image nearest the centre, which needs radius + 2 max ball radius < period / 2.
  MeasurementSphere(const Vec3& centre, double radius, const Vec3& period = {0, 0, 0});

  const Vec3& centre() const { return centre_; }
  double radius() const { return radius_; }
  double volume() const;

  // m^3, V_balls of Eq. 4.2-4.3: sum over balls of |B_k ∩ S| (closed form) minus, for every
  // overlapping pair, |B_i ∩ B_j ∩ S| so overlaps are counted once. Pairs come from the
  // positions (not the contact list). Triple ball overlaps are not subtracted back; they are
  // empty for equal balls whose overlaps are all below (2 - sqrt 3) R = 0.27 R.
  double ball_volume(const std::vector<Vec3>& x, const std::vector<double>& r) const;
  double porosity(const std::vector<Vec3>& x, const std::vector<double>& r) const;
  double solid_fraction(const std::vector<Vec3>& x, const std::vector<double>& r) const;

  // Eq. 4.4: mean number of contacts (the touching or bonded ball-ball contacts given,
  // Engine::contacts()) of the balls whose centres are inside; 0 when no centre is inside.
  double coordination(const std::vector<Vec3>& x, const std::vector<ContactRecord>& c) const;

  // Average stress, sigma_ab = -(1/V) sum_c f_a l_b with V the sphere volume, f the contact
  // force on ball i (= -record.force, the record holding the force on j) and l = x_j - x_i
  // the branch vector, over the contacts whose contact point x_i + (r_i - overlap/2) n is
  // inside. Sign: COMPRESSION POSITIVE (a repulsive contact force gives sigma_nn > 0), as the
  // wall stresses and the triaxial stresses of Eq. 7.1-7.2; strains are extension positive.
  // The tensor is returned as summed (not symmetrised).
  Tensor3 stress(const std::vector<Vec3>& x, const std::vector<double>& r,
                 const std::vector<ContactRecord>& c) const;

  SphereMeasurement measure(const std::vector<Vec3>& x, const std::vector<double>& r,
                            const std::vector<ContactRecord>& c) const;

 private:
  Vec3 near_image(const Vec3& p) const;             // the image of p nearest the centre
  Vec3 branch(const Vec3& a, const Vec3& b) const;  // b - a, nearest image
  // Whether the contact point of k lies inside; l = its branch vector x_j - x_i.
  bool contact_inside(const ContactRecord& k, const std::vector<Vec3>& x,
                      const std::vector<double>& r, Vec3& l) const;

  Vec3 centre_;
  double radius_;
  Vec3 period_;
};

// A cylindrical sample whose axis is parallel to z through (axis_x, axis_y), between platens
// at z_bottom and z_top.
struct CylinderSample {
  double axis_x = 0, axis_y = 0;   // m
  double z_bottom = 0, z_top = 0;  // m
  double radius = 0;               // m, sample (lateral wall) radius
  double height() const { return z_top - z_bottom; }
};

// SPEC 8: the two tracked spheres, {lower, upper}, centred on the axis at 1/4 and 3/4 of the
// height; radius = fraction x sample radius, capped at height / 4 so that the spheres stay
// between the platens and do not overlap. fraction <= 1 keeps them inside the cylinder; the
// default 0.8 also keeps them off the loose layer next to the walls.
std::array<MeasurementSphere, 2> sample_spheres(const CylinderSample& s, double fraction = 0.8);

}  // namespace dem
