// Compressed-sparse-row helpers shared by binning, pair lists and the reverse index:
// offsets from counts by an exclusive scan, and sorting of each short segment so that the
// content of a CSR row does not depend on the order threads filled it in.
#pragma once

#include "kernels/types.hpp"

namespace dem {

// offset(k) = sum of count(0..k-1) for k in [0, n]; returns offset(n).
template <class Exec, class Count>
int exclusive_scan(const Exec& exec, int n, const Count& count, const IntView& offset) {
  int total = 0;
  Kokkos::parallel_scan(
      "exclusive_scan", Kokkos::RangePolicy<Exec>(exec, 0, n + 1),
      KOKKOS_LAMBDA(const int k, int& running, const bool final) {
        const int c = k < n ? count(k) : 0;
        if (final) offset(k) = running;
        running += c;
      },
      total);
  return total;
}

// Insertion sort of values(begin..end): CSR rows hold a handful of entries.
KOKKOS_INLINE_FUNCTION void sort_segment(const IntView& values, int begin, int end) {
  for (int a = begin + 1; a < end; ++a) {
    const int key = values(a);
    int q = a - 1;
    while (q >= begin && values(q) > key) {
      values(q + 1) = values(q);
      --q;
    }
    values(q + 1) = key;
  }
}

// Sorts every row of a CSR structure.
template <class Exec>
void sort_rows(const Exec& exec, int rows, const IntView& offset, const IntView& values) {
  Kokkos::parallel_for(
      "sort_rows", Kokkos::RangePolicy<Exec>(exec, 0, rows),
      KOKKOS_LAMBDA(const int r) { sort_segment(values, offset(r), offset(r + 1)); });
}

}  // namespace dem
