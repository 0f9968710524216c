// band_width.hpp — an operator's size before it is built, for the work estimates of the programs
// that build operators of their own (Figs. 2, 3 and 5, the studies): the neighbours of its widest
// row, its bytes, and what building sbp or sbp2 takes.
#pragma once
#include <algorithm>
#include <cstddef>

#include "examples/operators/layout.hpp"
#include "examples/operators/sbp.hpp"
#include "sph.hpp"

namespace ex {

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
// The bytes and seconds of building sbp (degree 1) or sbp2 (degree 2) on those n particles
// (methods::sbp_build_cost), counted on the same sample of the layout.
inline methods::BuildCost sbp_build_cost(const methods::Layout& layout, std::size_t n, double h_ratio,
                                         const sph::Kernel& K, int degree) {
  return methods::sbp_build_cost(sample_of(layout, n, h_ratio, K), n, degree);
}

}  // namespace ex
