// Host copy of a contact set for checkpoints (src/run/checkpoint_file.hpp): the pair
// list, the overlaps and every per-pair array of the law's history by name (the
// History::each visitors of kernels/contact/). Restoring it reproduces the set exactly, so
// a resumed run continues bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kernels/types.hpp"

namespace dem {

struct NamedArray {
  std::string name;
  int width = 1;             // values per pair
  bool is_int = false;       // integer data in `integer`, else `real`
  std::vector<double> real;  // count x width, row-major
  std::vector<std::int64_t> integer;
};

struct ContactArrays {
  std::vector<std::int64_t> offset;  // CSR by first ball, n + 1
  std::vector<std::int64_t> first, second;
  std::vector<double> overlap;  // m
  std::vector<NamedArray> history;

  const NamedArray* find(const std::string& name) const {
    for (const NamedArray& a : history)
      if (a.name == name) return &a;
    return nullptr;
  }
};

namespace engine_detail {

// The first `count` items of a RealView, Vec3View or IntView as a NamedArray.
template <class View>
NamedArray to_named(const std::string& name, const View& v, int count) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  NamedArray a;
  a.name = name;
  a.width = View::rank == 2 ? static_cast<int>(v.extent(1)) : 1;
  a.is_int = std::is_integral_v<typename View::value_type>;
  for (int k = 0; k < count; ++k)
    for (int c = 0; c < a.width; ++c) {
      if constexpr (View::rank == 2) {
        a.real.push_back(static_cast<double>(h(k, c)));
      } else if constexpr (std::is_integral_v<typename View::value_type>) {
        a.integer.push_back(h(k));
      } else {
        a.real.push_back(static_cast<double>(h(k)));
      }
    }
  return a;
}

// Writes a NamedArray back into the first items of a View of the same shape.
template <class View>
void from_named(const NamedArray& a, const View& v, int count) {
  const int width = View::rank == 2 ? static_cast<int>(v.extent(1)) : 1;
  const std::size_t need = static_cast<std::size_t>(count) * width;
  if (a.width != width || (a.is_int ? a.integer.size() : a.real.size()) != need)
    throw std::runtime_error("checkpoint: contact array '" + a.name + "' has the wrong shape");
  auto h = Kokkos::create_mirror_view(v);
  Kokkos::deep_copy(h, v);
  for (int k = 0; k < count; ++k)
    for (int c = 0; c < width; ++c) {
      if constexpr (View::rank == 2) {
        h(k, c) = static_cast<typename View::value_type>(a.real[k * width + c]);
      } else if constexpr (std::is_integral_v<typename View::value_type>) {
        h(k) = static_cast<typename View::value_type>(a.integer[k]);
      } else {
        h(k) = static_cast<typename View::value_type>(a.real[k]);
      }
    }
  Kokkos::deep_copy(v, h);
}

}  // namespace engine_detail
}  // namespace dem
