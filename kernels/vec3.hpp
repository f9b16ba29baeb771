// Small 3-vector value type for kernels (registers, not storage).
#pragma once

#include "kernels/math.hpp"
#include "kernels/types.hpp"

namespace dem {

struct V3 {
  Real x, y, z;
};

KOKKOS_FORCEINLINE_FUNCTION V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
KOKKOS_FORCEINLINE_FUNCTION V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
KOKKOS_FORCEINLINE_FUNCTION V3 operator-(V3 a) { return {-a.x, -a.y, -a.z}; }
KOKKOS_FORCEINLINE_FUNCTION V3 operator*(Real s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
KOKKOS_FORCEINLINE_FUNCTION Real dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
KOKKOS_FORCEINLINE_FUNCTION V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
KOKKOS_FORCEINLINE_FUNCTION Real norm2(V3 a) { return dot(a, a); }
KOKKOS_FORCEINLINE_FUNCTION Real norm(V3 a) { return dsqrt(dot(a, a)); }

template <class View>
KOKKOS_FORCEINLINE_FUNCTION V3 load3(const View& v, int i) {
  return {v(i, 0), v(i, 1), v(i, 2)};
}
template <class View>
KOKKOS_FORCEINLINE_FUNCTION void store3(const View& v, int i, V3 a) {
  v(i, 0) = a.x;
  v(i, 1) = a.y;
  v(i, 2) = a.z;
}

}  // namespace dem
