// Measurement sphere (SPEC 8, Eq. 4.2-4.4). Ball volume inside the sphere S by inclusion-
// exclusion to second order: sum_k |B_k ∩ S| - sum_{i<j} |B_i ∩ B_j ∩ S|.
//
// Boundary-crossing lenses, |B_i ∩ B_j ∩ S| (triple_intersection_volume): the volume is
// integrated along the lens axis t (from c_i towards c_j). Each slice t is the intersection
// of two discs in the slice plane: the lens disc (radius rho(t) = min of the two balls'
// slice radii) and the slice of S (radius sigma(t)), whose centres are a constant e apart
// (the distance of S's centre from the lens axis); its area is the exact circle-circle
// intersection area A(t). The integral of A(t) is split at every point where A is not
// smooth: the lens ends, the lens plane (rho switches ball), the ends of S and the tangency
// points rho + sigma = e and |rho - sigma| = e (sign changes located on a 32-interval scan of
// each piece, then bisected to machine precision). On each piece A is either a quadratic
// (one disc inside the other) or smooth with (t - t0)^(3/2) ends, and is integrated by
// globally adaptive Gauss-Kronrod 7/15 to an estimated absolute error of 1e-13 x the lens
// volume (at most 400 panels; the estimate |K15 - G7| is far above the true error).
// Accuracy: against the same scheme at tolerance 1e-19 (20000 panels) over 11,000 random
// boundary-crossing lenses, the largest error is 1.1e-13 of the lens volume (median 6e-16),
// at about 25 us per lens; it matches the exact piecewise-quadratic integral for S centred
// on the lens axis to 1e-12 of the lens, and an independent 2-D chord integration
// (tests/unit/test_measurement_sphere.cpp) to that grid's own error (~5e-6 at 3000^2,
// shrinking as the grid is refined).
#include "measure/measurement_sphere.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace dem {
namespace {

constexpr double kPi = std::numbers::pi;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
double ball_vol(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// Gauss-Kronrod 7/15 nodes and weights (QUADPACK qk15).
constexpr double kXgk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
constexpr double kWgk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr double kWg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                           0.381830050505118944950369775488975,
                           0.417959183673469387755102040816327};

struct Panel {
  double a, b, value, error;
};

// Gauss-Kronrod 7/15 on [a, b]: the Kronrod value and |Kronrod - Gauss| as error estimate.
template <class F>
Panel gk15(const F& f, double a, double b) {
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const double fc = f(c);
  double k = fc * kWgk[7], g = fc * kWg[3];
  for (int n = 0; n < 7; ++n) {
    const double s = f(c - h * kXgk[n]) + f(c + h * kXgk[n]);
    k += kWgk[n] * s;
    if (n % 2 == 1) g += kWg[n / 2] * s;
  }
  return {a, b, k * h, std::abs(k - g) * h};
}

// Globally adaptive quadrature (QUADPACK QAG style) over the given breakpoints: bisects the
// panel of largest error estimate until the summed estimate is below `tol` or `max_panels`
// panels are used, so the cost is bounded whatever the integrand.
template <class F>
double adaptive_gk(const F& f, const std::vector<double>& cuts, double tol, int max_panels) {
  std::vector<Panel> panels;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k)
    if (cuts[k + 1] > cuts[k]) panels.push_back(gk15(f, cuts[k], cuts[k + 1]));
  auto by_error = [](const Panel& p, const Panel& q) { return p.error < q.error; };
  std::make_heap(panels.begin(), panels.end(), by_error);
  double error = 0;
  for (const Panel& p : panels) error += p.error;
  while (error > tol && static_cast<int>(panels.size()) < max_panels && !panels.empty()) {
    std::pop_heap(panels.begin(), panels.end(), by_error);
    const Panel worst = panels.back();
    panels.pop_back();
    const double mid = 0.5 * (worst.a + worst.b);
    if (!(mid > worst.a && mid < worst.b)) {  // cannot split further: keep it as is
      panels.push_back(worst);
      break;
    }
    const Panel left = gk15(f, worst.a, mid), right = gk15(f, mid, worst.b);
    error += left.error + right.error - worst.error;
    for (const Panel& p : {left, right}) {
      panels.push_back(p);
      std::push_heap(panels.begin(), panels.end(), by_error);
    }
  }
  double v = 0;
  for (const Panel& p : panels) v += p.value;
  return v;
}

// Adds to `roots` the sign changes of g on (a, b), bisected to machine precision.
template <class G>
void sign_changes(const G& g, double a, double b, std::vector<double>& roots) {
  constexpr int kScan = 32;
  double ta = a, ga = g(a);
  for (int n = 1; n <= kScan; ++n) {
    const double tb = n == kScan ? b : a + (b - a) * n / kScan;
    const double gb = g(tb);
    if ((ga < 0) != (gb < 0)) {
      double lo = ta, hi = tb;
      const bool lo_neg = ga < 0;
      for (int it = 0; it < 200 && hi - lo > 4e-16 * (std::abs(lo) + std::abs(hi)); ++it) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        ((g(mid) < 0) == lo_neg ? lo : hi) = mid;
      }
      roots.push_back(0.5 * (lo + hi));
    }
    ta = tb;
    ga = gb;
  }
}

}  // namespace

double sphere_intersection_volume(double r1, double r2, double d) {
  if (r1 <= 0 || r2 <= 0 || d >= r1 + r2) return 0.0;
  if (d <= std::abs(r1 - r2)) return ball_vol(std::min(r1, r2));
  const double h = r1 + r2 - d, q = r1 - r2;
  return kPi * h * h * (d * d + 2.0 * d * (r1 + r2) - 3.0 * q * q) / (12.0 * d);
}

double circle_intersection_area(double a, double b, double e) {
  if (a <= 0 || b <= 0 || e >= a + b) return 0.0;
  if (e <= std::abs(a - b)) return kPi * std::min(a, b) * std::min(a, b);
  // Half-chord and the centres' distances to the chord; angles by atan2, which stays
  // accurate near tangency (acos of a near-1 cosine does not).
  const double kite = (-e + a + b) * (e + a - b) * (e - a + b) * (e + a + b);
  const double hc = 0.5 * std::sqrt(std::max(0.0, kite)) / e;
  const double xa = (e * e + a * a - b * b) / (2.0 * e), xb = e - xa;
  return a * a * std::atan2(hc, xa) + b * b * std::atan2(hc, xb) - e * hc;
}

double triple_intersection_volume(const Vec3& ci, double ri, const Vec3& cj, double rj,
                                  const Vec3& centre, double radius) {
  const Vec3 dij = sub(cj, ci);
  const double d = norm(dij);
  if (d >= ri + rj || radius <= 0) return 0.0;
  if (d <= std::abs(ri - rj)) {  // the smaller ball lies inside the larger: lens = that ball
    const bool i_small = ri <= rj;
    return sphere_intersection_volume(i_small ? ri : rj, radius,
                                      norm(sub(i_small ? ci : cj, centre)));
  }
  const double lens = sphere_intersection_volume(ri, rj, d);
  const Vec3 u{dij[0] / d, dij[1] / d, dij[2] / d};
  const double tp = (d * d + ri * ri - rj * rj) / (2.0 * d);  // lens plane, from c_i along u
  // Bounding ball of the lens: its rim disc when both caps are at most hemispheres, else
  // the smaller ball (tp outside [0, d] means that ball's cap is the larger one).
  Vec3 bc;
  double br;
  if (tp >= 0 && tp <= d) {
    bc = {ci[0] + tp * u[0], ci[1] + tp * u[1], ci[2] + tp * u[2]};
    br = std::sqrt(std::max(0.0, ri * ri - tp * tp));
  } else {
    bc = ri <= rj ? ci : cj;
    br = std::min(ri, rj);
  }
  const double bd = norm(sub(bc, centre));
  if (bd + br <= radius) return lens;  // wholly inside S
  if (bd >= radius + br) return 0.0;   // wholly outside S

  const Vec3 cc = sub(centre, ci);
  const double tc = dot(cc, u);  // S's centre along the axis
  const Vec3 cross{cc[1] * u[2] - cc[2] * u[1], cc[2] * u[0] - cc[0] * u[2],
                   cc[0] * u[1] - cc[1] * u[0]};
  const double e = norm(cross);  // S's centre from the axis (no cancellation near the axis)
  const double t0 = std::max(d - rj, tc - radius), t1 = std::min(ri, tc + radius);
  if (t0 >= t1) return 0.0;
  auto rho = [&](double t) {
    return std::sqrt(std::max(0.0, std::min(ri * ri - t * t, rj * rj - (d - t) * (d - t))));
  };
  auto sigma = [&](double t) {
    return std::sqrt(std::max(0.0, radius * radius - (t - tc) * (t - tc)));
  };
  auto area = [&](double t) { return circle_intersection_area(rho(t), sigma(t), e); };

  std::vector<double> cuts{t0, t1};
  if (tp > t0 && tp < t1) cuts.push_back(tp);
  std::sort(cuts.begin(), cuts.end());
  std::vector<double> roots;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    sign_changes([&](double t) { return rho(t) + sigma(t) - e; }, a, b, roots);
    sign_changes([&](double t) { return rho(t) - sigma(t) - e; }, a, b, roots);
    sign_changes([&](double t) { return sigma(t) - rho(t) - e; }, a, b, roots);
  }
  cuts.insert(cuts.end(), roots.begin(), roots.end());
  std::sort(cuts.begin(), cuts.end());
  const double v = adaptive_gk(area, cuts, 1e-13 * lens, 400);
  return std::clamp(v, 0.0, lens);
}

MeasurementSphere::MeasurementSphere(const Vec3& centre, double radius, const Vec3& period)
    : centre_(centre), radius_(radius), period_(period) {
  if (!(radius > 0)) throw std::invalid_argument("measurement sphere: radius must be positive");
}

double MeasurementSphere::volume() const { return ball_vol(radius_); }

Vec3 MeasurementSphere::near_image(const Vec3& p) const {
  Vec3 out = p;
  for (int a = 0; a < 3; ++a)
    if (period_[a] > 0)
      out[a] = centre_[a] + (p[a] - centre_[a]) -
               period_[a] * std::round((p[a] - centre_[a]) / period_[a]);
  return out;
}

Vec3 MeasurementSphere::branch(const Vec3& a, const Vec3& b) const {
  Vec3 l = sub(b, a);
  for (int k = 0; k < 3; ++k)
    if (period_[k] > 0) l[k] -= period_[k] * std::round(l[k] / period_[k]);
  return l;
}

double MeasurementSphere::ball_volume(const std::vector<Vec3>& x,
                                      const std::vector<double>& r) const {
  if (x.size() != r.size()) throw std::invalid_argument("measurement sphere: x and r sizes differ");
  // Balls that reach into S, at their image nearest the centre.
  std::vector<Vec3> p;
  std::vector<double> q;
  double v = 0, rmax = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const Vec3 y = near_image(x[k]);
    const double dk = norm(sub(y, centre_));
    if (dk >= radius_ + r[k]) continue;
    v += sphere_intersection_volume(r[k], radius_, dk);
    p.push_back(y);
    q.push_back(r[k]);
    rmax = std::max(rmax, r[k]);
  }
  // Overlapping pairs among them (sweep along x), each lens inside S subtracted once.
  std::vector<int> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return p[a][0] < p[b][0]; });
  for (std::size_t s = 0; s < order.size(); ++s) {
    const int a = order[s];
    for (std::size_t t = s + 1; t < order.size(); ++t) {
      const int b = order[t];
      if (p[b][0] - p[a][0] >= q[a] + rmax) break;
      if (norm(sub(p[b], p[a])) >= q[a] + q[b]) continue;
      v -= triple_intersection_volume(p[a], q[a], p[b], q[b], centre_, radius_);
    }
  }
  return v;
}

double MeasurementSphere::porosity(const std::vector<Vec3>& x, const std::vector<double>& r) const {
  return 1.0 - ball_volume(x, r) / volume();
}

double MeasurementSphere::solid_fraction(const std::vector<Vec3>& x,
                                         const std::vector<double>& r) const {
  return ball_volume(x, r) / volume();
}

double MeasurementSphere::coordination(const std::vector<Vec3>& x,
                                       const std::vector<ContactRecord>& c) const {
  std::vector<int> count(x.size(), 0);
  for (const ContactRecord& k : c) {
    ++count.at(k.i);
    ++count.at(k.j);
  }
  long inside = 0, sum = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (norm(sub(near_image(x[k]), centre_)) < radius_) {
      ++inside;
      sum += count[k];
    }
  return inside > 0 ? static_cast<double>(sum) / static_cast<double>(inside) : 0.0;
}

bool MeasurementSphere::contact_inside(const ContactRecord& k, const std::vector<Vec3>& x,
                                       const std::vector<double>& r, Vec3& l) const {
  const Vec3 xi = near_image(x.at(k.i));
  l = branch(xi, x.at(k.j));
  const double d = norm(l);
  if (d <= 0) return false;
  const double reach = (r.at(k.i) - 0.5 * k.overlap) / d;  // contact point along l
  const Vec3 xc{xi[0] + reach * l[0], xi[1] + reach * l[1], xi[2] + reach * l[2]};
  return norm(sub(xc, centre_)) < radius_;
}

Tensor3 MeasurementSphere::stress(const std::vector<Vec3>& x, const std::vector<double>& r,
                                  const std::vector<ContactRecord>& c) const {
  Tensor3 s{};
  const double inv_v = 1.0 / volume();
  Vec3 l;
  for (const ContactRecord& k : c) {
    if (!contact_inside(k, x, r, l)) continue;
    // -(1/V) f_i l = +(1/V) f_j l, f_j = k.force: compression positive.
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s[a][b] += inv_v * k.force[a] * l[b];
  }
  return s;
}

SphereMeasurement MeasurementSphere::measure(const std::vector<Vec3>& x,
                                             const std::vector<double>& r,
                                             const std::vector<ContactRecord>& c) const {
  SphereMeasurement m;
  m.ball_volume = ball_volume(x, r);
  m.solid_fraction = m.ball_volume / volume();
  m.porosity = 1.0 - m.solid_fraction;
  for (const Vec3& p : x)
    if (norm(sub(near_image(p), centre_)) < radius_) ++m.balls_inside;
  m.coordination = coordination(x, c);
  m.stress = stress(x, r, c);
  Vec3 l;
  for (const ContactRecord& k : c)
    if (contact_inside(k, x, r, l)) ++m.contacts_inside;
  return m;
}

std::array<MeasurementSphere, 2> sample_spheres(const CylinderSample& s, double fraction) {
  const double h = s.height();
  if (!(h > 0) || !(s.radius > 0) || !(fraction > 0))
    throw std::invalid_argument("sample_spheres: height, radius and fraction must be positive");
  const double r = std::min(fraction * s.radius, 0.25 * h);
  return {MeasurementSphere({s.axis_x, s.axis_y, s.z_bottom + 0.25 * h}, r),
          MeasurementSphere({s.axis_x, s.axis_y, s.z_bottom + 0.75 * h}, r)};
}

}  // namespace dem
