// spectral.cpp — Gershgorin's bound and power iteration (spectral.hpp).
#include "spectral.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace methods {

double gershgorin_bound(const sph::Operator& D) {
  double bound = 0;
  for (std::size_t I = 0; I < D.rows(); ++I) {
    double sum = 0;
    for (std::size_t k = 0; k < D.width; ++k) sum += std::abs(D.c[I * D.width + k]);
    bound = std::max(bound, sum);
  }
  return bound;
}

double spectral_radius(const std::function<void(const Vec&, Vec&)>& A, std::size_t n,
                       int iterations) {
  Vec x(n), y, z;
  for (std::size_t i = 0; i < n; ++i) x[i] = std::sin(1.0 + 12.9898 * double(i));  // no symmetry
  double log_growth = 0;
  int counted = 0;
  for (int k = 0; k < iterations; ++k) {
    double nx = 0, nz = 0;
    for (double v : x) nx += v * v;
    A(x, y);
    A(y, z);
    for (double v : z) nz += v * v;
    if (nz == 0) return 0;
    if (2 * k >= iterations) {  // average log |λ|² over the second half: the transient is gone
      log_growth += 0.5 * std::log(nz / nx);
      ++counted;
    }
    const double scale = 1 / std::sqrt(nz);
    for (std::size_t i = 0; i < n; ++i) x[i] = z[i] * scale;
  }
  return std::exp(log_growth / (2 * counted));
}

}  // namespace methods
