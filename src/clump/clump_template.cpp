#include "clump/clump_template.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dem {
namespace {

constexpr double kPi = std::numbers::pi;

// Moments of a region about the template origin: volume, first moment, second moments
// M_ij = integral of x_i x_j dV.
struct Moments {
  double v = 0;
  ClumpVec s{0, 0, 0};
  ClumpMat m{};
  void add(const Moments& o, double sign) {
    v += sign * o.v;
    for (int i = 0; i < 3; ++i) {
      s[i] += sign * o.s[i];
      for (int j = 0; j < 3; ++j) m[i][j] += sign * o.m[i][j];
    }
  }
};

// The part z >= d (local axis u through the centre c) of a ball of radius R: with
// A(z) = pi (R^2 - z^2) the integrals of 1, z, z^2 and x^2 + y^2 over it are polynomials
// in d; d = -R gives the whole ball.
Moments cap(const ClumpVec& c, const ClumpVec& u, double R, double d) {
  const double R2 = R * R, d2 = d * d, d3 = d2 * d, d5 = d3 * d2;
  const double R5 = R2 * R2 * R;
  const double v = kPi * (2 * R2 * R / 3 - R2 * d + d3 / 3);
  const double sz = kPi * (R2 - d2) * (R2 - d2) / 4;
  const double szz = kPi * (2 * R5 / 15 - R2 * d3 / 3 + d5 / 5);
  const double srr = kPi / 2 * (8 * R5 / 15 - R2 * R2 * d + 2 * R2 * d3 / 3 - d5 / 5);
  Moments out;
  out.v = v;
  for (int i = 0; i < 3; ++i) {
    out.s[i] = c[i] * v + sz * u[i];
    for (int j = 0; j < 3; ++j) {
      const double local = szz * u[i] * u[j] + 0.5 * srr * ((i == j ? 1.0 : 0.0) - u[i] * u[j]);
      out.m[i][j] = c[i] * c[j] * v + c[i] * sz * u[j] + sz * u[i] * c[j] + local;
    }
  }
  return out;
}

double distance(const ClumpVec& a, const ClumpVec& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

bool overlap(const ClumpMember& a, const ClumpMember& b) {
  return distance(a.offset, b.offset) < a.radius + b.radius;
}

// Intersection of two balls: a ball when one holds the other, else two caps.
Moments lens(const ClumpMember& a, const ClumpMember& b) {
  const double D = distance(a.offset, b.offset);
  if (D <= std::abs(a.radius - b.radius)) {
    const ClumpMember& small = a.radius <= b.radius ? a : b;
    return cap(small.offset, {0, 0, 1}, small.radius, -small.radius);
  }
  const ClumpVec u{(b.offset[0] - a.offset[0]) / D, (b.offset[1] - a.offset[1]) / D,
                   (b.offset[2] - a.offset[2]) / D};
  const double h = (D * D + a.radius * a.radius - b.radius * b.radius) / (2 * D);
  Moments m = cap(a.offset, u, a.radius, h);
  m.add(cap(b.offset, {-u[0], -u[1], -u[2]}, b.radius, D - h), 1.0);
  return m;
}

bool has_triple_overlap(const std::vector<ClumpMember>& m) {
  for (std::size_t i = 0; i < m.size(); ++i)
    for (std::size_t j = i + 1; j < m.size(); ++j) {
      if (!overlap(m[i], m[j])) continue;
      for (std::size_t k = j + 1; k < m.size(); ++k)
        if (overlap(m[i], m[k]) && overlap(m[j], m[k])) return true;
    }
  return false;
}

Moments exact_moments(const std::vector<ClumpMember>& members) {
  Moments total;
  for (const ClumpMember& b : members)
    total.add(cap(b.offset, {0, 0, 1}, b.radius, -b.radius), 1.0);
  for (std::size_t i = 0; i < members.size(); ++i)
    for (std::size_t j = i + 1; j < members.size(); ++j)
      if (overlap(members[i], members[j])) total.add(lens(members[i], members[j]), -1.0);
  return total;
}

// Columns (x, y) on an n x n midpoint grid over the bounding box; along each column the
// union of the members' chords is merged and integrated exactly.
Moments column_moments(const std::vector<ClumpMember>& members, int n) {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const ClumpMember& b : members)
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], b.offset[a] - b.radius);
      hi[a] = std::max(hi[a], b.offset[a] + b.radius);
    }
  const double hx = (hi[0] - lo[0]) / n, hy = (hi[1] - lo[1]) / n, area = hx * hy;
  Moments out;
  std::vector<std::pair<double, double>> chords;
  for (int ix = 0; ix < n; ++ix) {
    const double x = lo[0] + (ix + 0.5) * hx;
    for (int iy = 0; iy < n; ++iy) {
      const double y = lo[1] + (iy + 0.5) * hy;
      chords.clear();
      for (const ClumpMember& b : members) {
        const double r2 = b.radius * b.radius - (x - b.offset[0]) * (x - b.offset[0]) -
                          (y - b.offset[1]) * (y - b.offset[1]);
        if (r2 <= 0) continue;
        const double s = std::sqrt(r2);
        chords.emplace_back(b.offset[2] - s, b.offset[2] + s);
      }
      if (chords.empty()) continue;
      std::sort(chords.begin(), chords.end());
      double z0 = chords[0].first, z1 = chords[0].second;
      const auto flush = [&](double a, double b) {
        const double l = b - a, z1m = (b * b - a * a) / 2, z2m = (b * b * b - a * a * a) / 3;
        out.v += area * l;
        out.s[0] += area * x * l, out.s[1] += area * y * l, out.s[2] += area * z1m;
        out.m[0][0] += area * x * x * l, out.m[1][1] += area * y * y * l;
        out.m[0][1] += area * x * y * l;
        out.m[0][2] += area * x * z1m, out.m[1][2] += area * y * z1m;
        out.m[2][2] += area * z2m;
      };
      for (std::size_t k = 1; k < chords.size(); ++k) {
        if (chords[k].first > z1) {
          flush(z0, z1);
          z0 = chords[k].first;
        }
        z1 = std::max(z1, chords[k].second);
      }
      flush(z0, z1);
    }
  }
  out.m[1][0] = out.m[0][1], out.m[2][0] = out.m[0][2], out.m[2][1] = out.m[1][2];
  return out;
}

// Doubles the grid until volume and second moments change by less than 1e-6 relative
// (Richardson-free: the midpoint rule converges at about h^1.5 on the chord edges).
Moments quadrature_moments(const std::vector<ClumpMember>& members) {
  Moments prev = column_moments(members, 100);
  for (int n = 200; n <= 6400; n *= 2) {
    Moments next = column_moments(members, n);
    double change = std::abs(next.v - prev.v) / next.v;
    for (int i = 0; i < 3; ++i)
      change = std::max(change, std::abs(next.m[i][i] - prev.m[i][i]) / std::abs(next.m[i][i]));
    prev = next;
    if (change < 1e-6) break;
  }
  return prev;
}

}  // namespace

UnionMoments union_moments(const ClumpTemplate& t) {
  if (t.members.empty()) throw std::invalid_argument("clump template: no members");
  for (const ClumpMember& b : t.members)
    if (!(b.radius > 0)) throw std::invalid_argument("clump template: member radius must be > 0");
  UnionMoments u;
  u.exact = !has_triple_overlap(t.members);
  const Moments m = u.exact ? exact_moments(t.members) : quadrature_moments(t.members);
  u.volume = m.v;
  for (int i = 0; i < 3; ++i) u.centroid[i] = m.s[i] / m.v;
  // Second moments about the centroid, then I = tr(C) 1 - C.
  ClumpMat c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c[i][j] = m.m[i][j] - m.v * u.centroid[i] * u.centroid[j];
  const double trace = c[0][0] + c[1][1] + c[2][2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) u.inertia[i][j] = (i == j ? trace : 0.0) - c[i][j];
  return u;
}

MassProperties mass_properties(const ClumpTemplate& t, double density) {
  if (!(density > 0)) throw std::invalid_argument("clump mass properties: density must be > 0");
  const UnionMoments u = union_moments(t);
  MassProperties p;
  p.volume = u.volume;
  p.mass = density * u.volume;
  p.centroid = u.centroid;
  p.exact = u.exact;
  Eigen::Matrix3d I;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) I(i, j) = p.inertia[i][j] = density * u.inertia[i][j];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  for (int i = 0; i < 3; ++i) {
    p.principal[i] = eig.eigenvalues()(i);
    for (int j = 0; j < 3; ++j) p.axes[i][j] = axes(i, j);
  }
  return p;
}

ClumpTemplate two_ball_clump(double equivalent_radius, double ratio) {
  if (!(ratio > 0 && ratio <= 1))
    throw std::invalid_argument("two_ball_clump: diameter ratio must be in (0, 1]");
  // Unit large radius: members at z = 0 (R = 1) and z = 1 (r = ratio), scaled after.
  ClumpTemplate unit{{{1.0, {0, 0, 0}}, {ratio, {0, 0, 1.0}}}};
  const UnionMoments u = union_moments(unit);
  const double scale =
      std::cbrt(4 * kPi * equivalent_radius * equivalent_radius * equivalent_radius / 3 / u.volume);
  ClumpTemplate t;
  for (const ClumpMember& b : unit.members)
    t.members.push_back({b.radius * scale, {0, 0, (b.offset[2] - u.centroid[2]) * scale}});
  return t;
}

}  // namespace dem
