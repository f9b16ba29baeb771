// Uniform-grid binning by counting sort. Balls inside a cell are kept in index order
// (an atomic fill followed by a per-cell sort), so the result is deterministic.
#pragma once

#include "kernels/box.hpp"
#include "kernels/csr.hpp"
#include "kernels/particles.hpp"

namespace dem {

struct CellGrid {
  Real lo[3] = {0, 0, 0};
  Real cell[3] = {1, 1, 1};  // m, cell edge per axis (>= the largest contact distance)
  int n[3] = {1, 1, 1};
  int periodic[3] = {0, 0, 0};

  KOKKOS_INLINE_FUNCTION int clamp_axis(int axis, int c) const {
    if (periodic[axis]) {
      c %= n[axis];
      return c < 0 ? c + n[axis] : c;
    }
    return c < 0 ? 0 : (c >= n[axis] ? n[axis] - 1 : c);
  }
  KOKKOS_INLINE_FUNCTION int axis_cell(int axis, Real x) const {
    return clamp_axis(axis, static_cast<int>(dfloor((x - lo[axis]) / cell[axis])));
  }
  KOKKOS_INLINE_FUNCTION int index(int cx, int cy, int cz) const {
    return (cz * n[1] + cy) * n[0] + cx;
  }
  int count() const { return n[0] * n[1] * n[2]; }
};

struct Bins {
  IntView cell_of;  // cell of each ball
  IntView offset;   // CSR offsets, size cells + 1
  IntView balls;    // ball indices grouped by cell, ascending inside a cell
};

template <class Exec>
Bins bin_particles(const Exec& exec, const ParticleViews& p, const CellGrid& grid) {
  using Policy = Kokkos::RangePolicy<Exec>;
  const int n = p.stored();  // ghosts too: they are pair partners of local balls
  const int cells = grid.count();
  Bins b{IntView("cell_of", n), IntView("cell_offset", cells + 1), IntView("cell_balls", n)};
  IntView fill("cell_fill", cells);
  auto x = p.x;
  auto cell_of = b.cell_of;
  Kokkos::parallel_for(
      "bin_assign", Policy(exec, 0, n), KOKKOS_LAMBDA(const int i) {
        const int c = grid.index(grid.axis_cell(0, x(i, 0)), grid.axis_cell(1, x(i, 1)),
                                 grid.axis_cell(2, x(i, 2)));
        cell_of(i) = c;
        Kokkos::atomic_fetch_add(&fill(c), 1);
      });
  auto offset = b.offset;
  exclusive_scan(exec, cells, fill, offset);
  Kokkos::deep_copy(exec, fill, 0);
  auto balls = b.balls;
  Kokkos::parallel_for(
      "bin_fill", Policy(exec, 0, n), KOKKOS_LAMBDA(const int i) {
        const int c = cell_of(i);
        balls(offset(c) + Kokkos::atomic_fetch_add(&fill(c), 1)) = i;
      });
  sort_rows(exec, cells, offset, balls);
  exec.fence();
  return b;
}

}  // namespace dem
