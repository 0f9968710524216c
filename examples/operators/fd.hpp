// fd.hpp — the textbook baseline the scenes compare with: three-point differences, the
// non-uniform formulas (exact for quadratics), one-sided at an end without mirrors. Each is an
// sph::Builder: a function of sph::Particles returning an sph::Operator, built like the core's.
#pragma once
#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph.hpp"

namespace methods {

using sph::Vec;

// Row I of a three-point operator reads u_{I−1}, u_I, u_{I+1} (the end rows the three
// nearest points): a window of width 3 whose first column is clamped into [0, N − 3].
inline sph::Operator three_point(std::size_t N) {
  if (N < 3) throw std::invalid_argument("three-point differences need n >= 3 particles, got " + std::to_string(N));
  std::vector<std::size_t> first(N);
  for (std::size_t I = 0; I < N; ++I) first[I] = I == 0 ? 0 : std::min(I - 1, N - 3);
  return sph::Operator(first, 3);
}

// The derivatives at x0 of the quadratic through (x0, u0), (x0 + a, u1), (x0 + b, u2):
//   u_x  = −(1/a + 1/b) u0 + b/(a(b − a)) u1 − a/(b(b − a)) u2,
//   u_xx = 2 [u0/(ab) + u1/(a(a − b)) + u2/(b(b − a))].
// Inside, a = −(x_I − x_{I−1}) and b = x_{I+1} − x_I give the central formulas
// (uniform: (u_{I+1} − u_{I−1})/2Δx and (u_{I−1} − 2u_I + u_{I+1})/Δx²); at an end, the two
// nearest points on its one side.
inline sph::Operator fd(const sph::Particles& P, bool second) {
  const std::size_t N = P.size();
  sph::Operator D = three_point(N);
  for (std::size_t I = 0; I < N; ++I) {
    const std::size_t i0 = I, i1 = I == 0 ? 1 : I == N - 1 ? N - 2 : I - 1, i2 = I == 0 ? 2 : I == N - 1 ? N - 3 : I + 1;
    const double a = P.x[i1] - P.x[i0], b = P.x[i2] - P.x[i0];
    if (second) {
      D.at(I, i0) = 2 / (a * b);
      D.at(I, i1) = 2 / (a * (a - b));
      D.at(I, i2) = 2 / (b * (b - a));
    } else {
      D.at(I, i0) = -(1 / a + 1 / b);
      D.at(I, i1) = b / (a * (b - a));
      D.at(I, i2) = -a / (b * (b - a));
    }
  }
  return D;
}
inline sph::Operator fd_dx(const sph::Particles& P) { return fd(P, false); }
inline sph::Operator fd_dxx(const sph::Particles& P) { return fd(P, true); }

}  // namespace methods
