// Device-clean math functions across Kokkos 3.4 (Experimental namespace) and 4.x.
#pragma once

#include <Kokkos_Core.hpp>

namespace dem {

#if KOKKOS_VERSION >= 30700
namespace kmath = Kokkos;
#else
namespace kmath = Kokkos::Experimental;
#endif

template <class T>
KOKKOS_FORCEINLINE_FUNCTION T dsqrt(T x) {
  return kmath::sqrt(x);
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T dpow(T x, T y) {
  return kmath::pow(x, y);
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T dlog(T x) {
  return kmath::log(x);
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T dcos(T x) {
  return kmath::cos(x);
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T dsin(T x) {
  return kmath::sin(x);
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T dabs(T x) {
  return x < T(0) ? -x : x;
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T dfloor(T x) {
  return kmath::floor(x);
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T dmin(T a, T b) {
  return a < b ? a : b;
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T dmax(T a, T b) {
  return a > b ? a : b;
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T dsign(T x) {
  return x > T(0) ? T(1) : (x < T(0) ? T(-1) : T(0));
}

}  // namespace dem
