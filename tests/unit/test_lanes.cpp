// The lane types of kernels/lane.hpp: the Burgers law is written once and instantiated on
// Real (the generic kernels) and on the eight-lane D8 (the AVX-512 kernel). These tests
// check, on inputs that include NaN, signed zeros and infinities, that every D8 operation
// and every law function gives lane by lane the bits of its Real instantiation. The
// whole-kernel comparison is FastPaths.BurgersPairKernelIsBitIdenticalToTheGenericKernel.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <limits>

#include "kernels/contact/composed_law.hpp"
#include "kernels/simd_lane_avx512.hpp"

namespace dem {
namespace {

#if defined(DEM_HAVE_AVX512)
using simd::D8;
using simd::M8;
using Lanes8 = std::array<double, 8>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Loaded behind a barrier, so that neither side is folded at compile time (below).
D8 load8(const Lanes8& a) {
  __m512d v = _mm512_loadu_pd(a.data());
  asm volatile("" : "+v"(v));
  return v;
}
Lanes8 store8(D8 v) {
  Lanes8 a;
  _mm512_storeu_pd(a.data(), v.v);
  return a;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
// The scalar side computes at run time, as the kernels do: the compiler's constant folding
// of a NaN operation need not give the processor's NaN bits.
double opaque(double x) {
  asm volatile("" : "+x"(x));
  return x;
}

// Every lane of `got` has the bits of `want(lane)`.
template <class F>
void expect_lanes(const char* what, D8 got, F&& want) {
  const Lanes8 g = store8(got);
  for (int l = 0; l < 8; ++l)
    EXPECT_TRUE(same_bits(g[l], want(l)))
        << what << ", lane " << l << ": " << g[l] << " against " << want(l);
}
template <class F>
void expect_mask(const char* what, M8 got, F&& want) {
  for (int l = 0; l < 8; ++l)
    EXPECT_EQ(((got.bits >> l) & 1) != 0, static_cast<bool>(want(l))) << what << ", lane " << l;
}

const Lanes8 kA{kNaN, -0.0, 0.0, kInf, -kInf, 1e-300, -3.5, 2.0};
const Lanes8 kB{1.0, 0.0, -0.0, kInf, 2.0, kNaN, -3.5, 0.25};

TEST(Lanes, EightLaneOperationsGiveTheBitsOfTheirScalarOperations) {
  const D8 a = load8(kA), b = load8(kB);
  expect_lanes("a + b", a + b, [](int l) { return opaque(kA[l]) + opaque(kB[l]); });
  expect_lanes("a - b", a - b, [](int l) { return opaque(kA[l]) - opaque(kB[l]); });
  expect_lanes("a * b", a * b, [](int l) { return opaque(kA[l]) * opaque(kB[l]); });
  expect_lanes("a / b", a / b, [](int l) { return opaque(kA[l]) / opaque(kB[l]); });
  expect_lanes("-a", -a, [](int l) { return -opaque(kA[l]); });
  expect_lanes("lsqrt(b)", lsqrt(b), [](int l) { return lsqrt(opaque(kB[l])); });
  expect_lanes("D8(x)", D8(-0.0), [](int) { return -0.0; });
  expect_mask("a < b", a < b, [](int l) { return opaque(kA[l]) < opaque(kB[l]); });
  expect_mask("a <= b", a <= b, [](int l) { return opaque(kA[l]) <= opaque(kB[l]); });
  expect_mask("a > b", a > b, [](int l) { return opaque(kA[l]) > opaque(kB[l]); });
  expect_mask("a >= b", a >= b, [](int l) { return opaque(kA[l]) >= opaque(kB[l]); });
  expect_mask("a == b", a == b, [](int l) { return opaque(kA[l]) == opaque(kB[l]); });
  expect_mask("!(a <= b)", !(a <= b), [](int l) { return !(opaque(kA[l]) <= opaque(kB[l])); });
  expect_mask("a < b && a > 0", a < b && a > D8(0.0),
              [](int l) { return opaque(kA[l]) < opaque(kB[l]) && opaque(kA[l]) > 0; });
  expect_mask("a < b || a > 0", a < b || a > D8(0.0),
              [](int l) { return opaque(kA[l]) < opaque(kB[l]) || opaque(kA[l]) > 0; });
  expect_lanes("select(a < b, a, b)", select(a < b, a, b), [](int l) {
    return select(opaque(kA[l]) < opaque(kB[l]), opaque(kA[l]), opaque(kB[l]));
  });
  expect_lanes("lmin", lmin(a, b), [](int l) { return dmin(opaque(kA[l]), opaque(kB[l])); });
  expect_lanes("lmax", lmax(a, b), [](int l) { return dmax(opaque(kA[l]), opaque(kB[l])); });
  expect_lanes("choose",
               choose(
                   a > b, [&] { return a * b; }, [&] { return a - b; }),
               [](int l) {
                 return opaque(kA[l]) > opaque(kB[l]) ? opaque(kA[l]) * opaque(kB[l])
                                                      : opaque(kA[l]) - opaque(kB[l]);
               });
}

// The film's four cases in the lanes: not formed (A = 0), open (A > 0), squeezed shut
// (T + dU/2 <= 0) and re-opening (A = -1), and a NaN separation.
TEST(Lanes, FilmOnEightLanesGivesTheScalarBits) {
  FilmParams film;
  film.prepare();
  const Lanes8 t{5e-5, 5e-5, 4e-5, 1e-6, 2e-5, 5e-5, 5e-5, 3e-5};
  const Lanes8 a{0.0, 10.0, 12.0, 9.0, -1.0, -1.0, 10.0, 11.0};
  const Lanes8 du{1e-6, -2e-6, 3e-6, -4e-6, 2e-6, -1.2e-4, kNaN, 0.0};
  const FilmStateOf<D8> got = film_advanced(film, FilmStateOf<D8>{load8(t), load8(a)}, load8(du));
  const auto want = [&](int l) {
    return film_advanced(film, FilmStateOf<Real>{opaque(t[l]), opaque(a[l])}, opaque(du[l]));
  };
  expect_lanes("half thickness", got.half_thickness, [&](int l) { return want(l).half_thickness; });
  expect_lanes("aspect ratio", got.aspect_ratio, [&](int l) { return want(l).aspect_ratio; });
  expect_lanes("tension scale", film_tension_scale(film, got.aspect_ratio),
               [&](int l) { return film_tension_scale(film, want(l).aspect_ratio); });
}

// Overlaps on both sides of 0 before and after the step (the element of each side starts
// relaxed when the contact enters it), for the default model with a film and the modified
// model (elastic compression).
template <bool E, bool F>
void expect_element_steps_match() {
  SCOPED_TRACE(::testing::Message() << "BurgersNormal<" << E << ", " << F << ">");
  BurgersNormal<E, F> law;
  law.compression = {2e7, 5e6, 1e7, 4e5};
  law.ec = 3e7;
  law.tension = {1e7, 2e6, 5e6, 3e5};
  law.prepare(1e-6);
  const Lanes8 u{1e-6, -1e-6, 2e-6, -2e-6, 0.0, -0.0, 3e-7, kNaN};
  const Lanes8 u0{2e-6, -3e-6, -1e-6, 1e-6, 1e-6, -1e-6, 0.0, 1e-6};
  const Lanes8 f{3.0, -2.0, 1.5, 4.0, 0.5, -0.5, 0.0, 1.0};
  const Lanes8 uk{1e-7, -2e-7, 3e-7, 1e-7, 0.0, -1e-7, 0.0, 1e-7};
  const Lanes8 a{10.0, 12.0, 0.0, -1.0, 9.0, 11.0, 10.0, 10.0};
  const BurgersElementOf<D8> got = law.element_step(law.template steps<D8>(), load8(u), load8(u0),
                                                    load8(f), load8(uk), load8(a));
  const auto want = [&](int l) {
    return law.element_step(law.template steps<Real>(), opaque(u[l]), opaque(u0[l]), opaque(f[l]),
                            opaque(uk[l]), opaque(a[l]));
  };
  expect_lanes("force", got.force, [&](int l) { return want(l).force; });
  expect_lanes("f", got.f, [&](int l) { return want(l).f; });
  expect_lanes("uk", got.uk, [&](int l) { return want(l).uk; });
}

TEST(Lanes, NormalBurgersElementOnEightLanesGivesTheScalarBits) {
  expect_element_steps_match<false, true>();
  expect_element_steps_match<false, false>();
  expect_element_steps_match<true, false>();
  expect_element_steps_match<true, true>();
}

TEST(Lanes, BondBreaksAndSlipOnEightLanesGiveTheScalarDecisions) {
  const Lanes8 fn{-2.0, -1.0, 0.5, -0.0, kNaN, -3.0, -1.5, 2.0};
  const Lanes8 phi{1.0, 1.0, 1.0, 0.0, 1.0, 0.0, 2.0, -1.0};
  const Lanes8 fs2{0.5, 1.0, 2.0, 0.0, 1.0, kNaN, 3.9, 4.1};
  const D8 n = load8(fn), p = load8(phi), s = load8(fs2);
  expect_mask("tension", breaks_in_tension(n, p),
              [&](int l) { return breaks_in_tension(opaque(fn[l]), opaque(phi[l])); });
  expect_mask("shear", breaks_in_shear(s, p),
              [&](int l) { return breaks_in_shear(opaque(fs2[l]), opaque(phi[l])); });
  expect_mask("slips", slips(s, n), [&](int l) { return slips(opaque(fs2[l]), opaque(fn[l])); });
  expect_lanes("slip factor", slip_factor(s, n),
               [&](int l) { return slip_factor(opaque(fs2[l]), opaque(fn[l])); });
}
#else
TEST(Lanes, EightLaneOperationsGiveTheBitsOfTheirScalarOperations) {
  GTEST_SKIP() << "no AVX-512 lane type in this build (kernels/simd_avx512.hpp)";
}
#endif

}  // namespace
}  // namespace dem
