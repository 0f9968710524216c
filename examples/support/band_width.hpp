// band_width.hpp — an operator's size before it is built, for the work estimates of the programs
// that build operators of their own (Figs. 2, 3 and 5, the studies): the neighbours of its widest
// row, its bytes, and the form of what a build costs (sbp's and sbp2's: methods::sbp_build_cost).
#pragma once
#include <algorithm>
#include <cstddef>

#include "examples/operators/layout.hpp"
#include "sph.hpp"

namespace ex {

// What building an operator costs, said before it is built: the bytes held at the peak and the
// wall time.
struct BuildCost {
  double bytes = 0, seconds = 0;
  double threads = 1;  // on which the seconds are spent at once (so seconds × threads of CPU time)
};

// The bytes of a banded operator of rows × width coefficients (8 B each, plus the row's first
// index), as sph::Operator stores it.
inline double operator_bytes(double rows, double width) { return rows * (width * 8 + 8); }

// The neighbours of the widest row (sph::neighbour_operator's band width, which every operator
// on the layout shares), counted on the particles.
inline std::size_t band_width(const sph::Particles& P) {
  std::size_t width = 1;
  for (std::size_t I = 0; I < P.size(); ++I) {
    const auto [a, b] = P.near(P.x[I]);
    width = std::max(width, b - a);
  }
  return width;
}
// The same before any particle is placed: n particles placed by layout, h = h_ratio × the mean
// spacing, kernel K. Counted on the layout itself, at up to 100001 particles: h scales with the
// spacing, so beyond that the count no longer grows with n. Costs O(n log n) for n ≤ 100001.
inline sph::Particles sample_of(const methods::Layout& layout, std::size_t n, double h_ratio, const sph::Kernel& K) {
  const sph::Vec x = layout.on(0, 1, std::min<std::size_t>(n, 100001));
  return sph::Particles(x, h_ratio * sph::mean_spacing(x), K);
}
inline std::size_t band_width(const methods::Layout& layout, std::size_t n, double h_ratio, const sph::Kernel& K) {
  return band_width(sample_of(layout, n, h_ratio, K));
}
}  // namespace ex
