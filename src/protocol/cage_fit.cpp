#include "protocol/cage_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dem {
namespace {

CageVec sub(const CageVec& a, const CageVec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const CageVec& a, const CageVec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const CageVec& a) { return std::sqrt(dot(a, a)); }

// Gradient of cage_clearance at x: a unit vector (away from a ball, along a platen normal,
// towards a cylinder axis).
CageVec clearance_gradient(const CageObstacle& o, const CageVec& x) {
  switch (o.kind) {
    case CageObstacle::kBall: {
      const CageVec d = sub(x, o.point);
      const double n = norm(d);
      return n > 0 ? CageVec{d[0] / n, d[1] / n, d[2] / n} : CageVec{0, 0, 0};
    }
    case CageObstacle::kPlaten:
      return o.normal;
    case CageObstacle::kCylinder: {
      const double dx = x[0] - o.point[0], dy = x[1] - o.point[1], n = std::hypot(dx, dy);
      return n > 0 ? CageVec{-dx / n, -dy / n, 0} : CageVec{0, 0, 0};
    }
  }
  return {0, 0, 0};
}

double min_clearance(const std::vector<CageObstacle>& obstacles, const CageVec& x) {
  double m = std::numeric_limits<double>::infinity();
  for (const CageObstacle& o : obstacles) m = std::min(m, cage_clearance(o, x));
  return m;
}

// Min-norm point of the convex hull of g (3D): unless the origin is inside, it lies in the
// hull of at most three of them. Candidates are the min-norm points of the affine hulls of
// every subset of one to three vectors with positive barycentric weights; the answer is the
// one with d.g_j >= d.d for all j. Zero when none qualifies (origin enclosed).
CageVec min_norm_in_hull(const std::vector<CageVec>& g) {
  const std::size_t n = g.size();
  const auto optimal = [&](const CageVec& d) {
    const double dd = dot(d, d);
    for (const CageVec& v : g)
      if (dot(d, v) < dd - 1e-12) return false;
    return true;
  };
  CageVec best{0, 0, 0};
  double best_norm = std::numeric_limits<double>::infinity();
  const auto consider = [&](const CageVec& d) {
    const double dn = norm(d);
    if (dn < best_norm && optimal(d)) best = d, best_norm = dn;
  };
  for (std::size_t a = 0; a < n; ++a) {
    consider(g[a]);
    for (std::size_t b = a + 1; b < n; ++b) {
      const CageVec e = sub(g[b], g[a]);  // d = g_a + t e
      const double ee = dot(e, e);
      if (ee > 0) {
        const double t = -dot(g[a], e) / ee;
        if (t > 0 && t < 1) consider({g[a][0] + t * e[0], g[a][1] + t * e[1], g[a][2] + t * e[2]});
      }
      for (std::size_t c = b + 1; c < n; ++c) {
        const CageVec f = sub(g[c], g[a]);  // d = g_a + s e + t f: 2x2 normal equations
        const double ef = dot(e, f), ff = dot(f, f), det = ee * ff - ef * ef;
        if (!(det > 1e-14 * ee * ff)) continue;
        const double ae = dot(g[a], e), af = dot(g[a], f);
        const double s = (-ae * ff + af * ef) / det, t = (-af * ee + ae * ef) / det;
        if (s > 0 && t > 0 && s + t < 1)
          consider({g[a][0] + s * e[0] + t * f[0], g[a][1] + s * e[1] + t * f[1],
                    g[a][2] + s * e[2] + t * f[2]});
      }
    }
  }
  return std::isfinite(best_norm) ? best : CageVec{0, 0, 0};
}

}  // namespace

double cage_clearance(const CageObstacle& o, const CageVec& x) {
  switch (o.kind) {
    case CageObstacle::kBall:
      return norm(sub(x, o.point)) - o.radius;
    case CageObstacle::kPlaten:
      return dot(sub(x, o.point), o.normal);
    case CageObstacle::kCylinder:
      return o.radius - std::hypot(x[0] - o.point[0], x[1] - o.point[1]);
  }
  return 0;
}

CageFit fit_in_cage(const std::vector<CageObstacle>& obstacles, const CageVec& start, double scale,
                    double max_move) {
  CageVec x = start;
  double m = min_clearance(obstacles, x);
  double eps = 0.05 * scale;
  std::vector<CageVec> grads;
  for (int iter = 0; iter < 2000 && eps > 1e-12 * scale; ++iter) {
    grads.clear();
    for (const CageObstacle& o : obstacles)
      if (cage_clearance(o, x) <= m + eps) grads.push_back(clearance_gradient(o, x));
    const CageVec d = min_norm_in_hull(grads);
    const double dn = norm(d);
    if (dn < 1e-9) {  // caged within eps: refine
      eps *= 0.1;
      continue;
    }
    bool improved = false;
    for (double t = eps / dn; t > 1e-3 * eps; t *= 0.5) {
      const CageVec xn{x[0] + t * d[0] / dn, x[1] + t * d[1] / dn, x[2] + t * d[2] / dn};
      if (norm(sub(xn, start)) > max_move) continue;
      const double mn = min_clearance(obstacles, xn);
      if (mn > m) {
        x = xn, m = mn, improved = true;
        break;
      }
    }
    if (!improved) eps *= 0.1;
  }
  CageFit fit;
  fit.centre = x;
  fit.radius = m;
  grads.clear();
  for (const CageObstacle& o : obstacles)
    if (cage_clearance(o, x) <= m + 1e-8 * scale) {
      ++fit.touching;
      grads.push_back(clearance_gradient(o, x));
    }
  fit.caged = fit.touching >= 4 && norm(min_norm_in_hull(grads)) < 1e-6;
  return fit;
}

}  // namespace dem
