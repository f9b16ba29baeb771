// The law-independent start of the AVX-512 pair kernels (linear_avx512.hpp,
// burgers_avx512.hpp): the two balls of eight consecutive pairs, their separation and the
// contact kinematics, lane by lane the operations of PairKernel (pair_forces.hpp) and
// contact_point_velocity (geometry.hpp) in the same order.
#pragma once

#include "kernels/simd_avx512.hpp"

#ifdef DEM_HAVE_AVX512

#include "kernels/box.hpp"
#include "kernels/particles.hpp"
#include "kernels/schedule.hpp"

DEM_AVX512_WARNINGS_OFF
namespace dem::simd {

// Raw ball arrays and the box's periodic images, taken once per kernel launch.
struct BallRows {
  const double *x, *v, *w, *radius, *mass;
  int n;
  int periodic[3];
  double half[3], len[3];

  BallRows(const ParticleViews& p, const Box& box)
      : x(p.x.data()),
        v(p.v.data()),
        w(p.w.data()),
        radius(p.radius.data()),
        mass(p.mass.data()),
        n(p.n) {
    for (int a = 0; a < 3; ++a) {
      periodic[a] = box.periodic[a];
      half[a] = Real(0.5) * box.len[a];
      len[a] = box.len[a];
    }
  }
};

// Raw arrays of a contact set's pair list and per-pair results.
struct PairRows {
  const int *first, *second;
  double *force, *torque, *overlap;
  template <class Set>
  explicit PairRows(const Set& set)
      : first(set.pairs.first.data()),
        second(set.pairs.second.data()),
        force(set.results.force.data()),
        torque(set.results.torque.data()),
        overlap(set.results.overlap.data()) {}
};

// Pairs k0 .. k0 + 7: ball indices (and 3 x index) and the first balls' row access.
struct PairBlock {
  __m256i vi, vj, i3, j3;
  NearRows ir;
};
inline PairBlock pair_block(const int* first, const int* second, int k0, int n) {
  PairBlock b;
  b.vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(first + k0));
  b.vj = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(second + k0));
  b.i3 = _mm256_add_epi32(_mm256_add_epi32(b.vi, b.vi), b.vi);
  b.j3 = _mm256_add_epi32(_mm256_add_epi32(b.vj, b.vj), b.vj);
  b.ir = near_rows(first, k0, n, b.vi);
  return b;
}

// Separation d = x_j - x_i (minimum image), its length and the overlap U = ri + rj - |d|.
struct PairSeparation {
  W3 d;
  __m512d dist, ri, rj, u;
};
inline PairSeparation pair_separation(const PairBlock& b, const BallRows& balls) {
  PairSeparation s;
  const W3 xi = rows3(b.ir, balls.x, b.i3), xj = gather3(balls.x, b.j3);
  s.d = sub(xj, xi);
  if (balls.periodic[0]) s.d.x = image(s.d.x, balls.half[0], balls.len[0]);
  if (balls.periodic[1]) s.d.y = image(s.d.y, balls.half[1], balls.len[1]);
  if (balls.periodic[2]) s.d.z = image(s.d.z, balls.half[2], balls.len[2]);
  s.dist = _mm512_sqrt_pd(dot(s.d, s.d));
  s.ri = rows1(b.ir, balls.radius, b.vi);
  s.rj = _mm512_i32gather_pd(b.vj, balls.radius, 8);
  s.u = sub(add(s.ri, s.rj), s.dist);
  return s;
}

// ContactGeometry's n, lever arms, relative contact-point velocity and mean spin.
struct PairKinematics {
  W3 n;
  __m512d li, lj;
  W3 vrel, spin;
};
inline PairKinematics pair_kinematics(const PairBlock& b, const PairSeparation& s,
                                      const BallRows& balls) {
  PairKinematics g;
  g.n = mul(_mm512_div_pd(set1(1.0), s.dist), s.d);
  const __m512d hu = mul(set1(0.5), s.u);
  g.li = sub(s.ri, hu);
  g.lj = sub(s.rj, hu);
  const W3 wi = rows3(b.ir, balls.w, b.i3), wj = gather3(balls.w, b.j3);
  const W3 vvi = rows3(b.ir, balls.v, b.i3), vvj = gather3(balls.v, b.j3);
  g.vrel = sub(sub(vvj, vvi), cross(add(mul(g.li, wi), mul(g.lj, wj)), g.n));
  g.spin = mul(set1(0.5), add(wi, wj));
  return g;
}

// Blocks of eight pairs: body(k0) for each whole block, tail(k) (the generic per-pair code)
// for the last count % 8 pairs; split over threads as kernels/schedule.hpp says for `balls`.
template <class Exec, class Tail, class Body>
void for_each_pair_block(const Exec& exec, const char* name, int count, int balls, const Tail& tail,
                         const Body& body) {
  const int blocks = count / 8;
  for_items(exec, name, blocks + 1, steal_work(balls), 32, [=](const int blk) {
    const int k0 = 8 * blk;
    if (blk == blocks) {
      for (int k = k0; k < count; ++k) tail(k);
      return;
    }
    body(k0);
  });
}

}  // namespace dem::simd
DEM_AVX512_WARNINGS_ON

#endif
