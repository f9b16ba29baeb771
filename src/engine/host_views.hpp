// Host copies of device Views for the engine's host-side API (internal to src/engine).
#pragma once

#include <array>
#include <vector>

#include "kernels/types.hpp"

namespace dem::engine_detail {

template <class View>
auto host_copy(const View& v) {
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
}

inline std::vector<std::array<double, 3>> to_vec3(const Vec3View& v, int n) {
  auto h = host_copy(v);
  std::vector<std::array<double, 3>> out(n);
  for (int i = 0; i < n; ++i) out[i] = {h(i, 0), h(i, 1), h(i, 2)};
  return out;
}

inline void from_vec3(const Vec3View& v, const std::vector<std::array<double, 3>>& src) {
  auto h = Kokkos::create_mirror_view(v);
  for (std::size_t i = 0; i < src.size(); ++i)
    for (int a = 0; a < 3; ++a) h(i, a) = static_cast<Real>(src[i][a]);
  Kokkos::deep_copy(v, h);
}

}  // namespace dem::engine_detail
