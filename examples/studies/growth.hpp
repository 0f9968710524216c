// growth.hpp — how fast the bar's semi-discrete system grows, for the stability studies
// (stability --map, docs/stability.md): max Re λ over the eigenvalues λ of the assembled operator,
// by power iteration on leapfrog's one-step map or, up to max_exact_n particles, exactly from
// every eigenvalue (examples/support/dense_eigen.hpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "examples/operators/spectral.hpp"
#include "examples/scenes/bar.hpp"
#include "examples/support/dense_eigen.hpp"
#include "sph.hpp"

namespace bar {

// The largest growth rate max Re λ [1/s] of the semi-discrete system: zero when every eigenvalue
// is imaginary. By power iteration on leapfrog's one-step map M at a quarter of its limit, zero
// boundary data, over `transits` times L/c: leapfrog is time-reversible, so ρ(M) = 1 exactly when
// the λ are imaginary, and ln ρ(M)/Δt ≥ max Re λ otherwise (at most 3 % above it at this Δt)
// once the iteration has converged: a slowly growing mode reads low over a short run. v enters
// M as ρc·v and both are weighted by the square root of the particle's cell, so that the
// Euclidean norm is the wave energy ½ Σ Δx_I (ρv² + σ²/E) (up to a constant). docs/stability.md measures its noise.
inline double max_growth_rate(Config cfg, double transits = 10) {
  cfg.p0 = 0;
  cfg.integrator = sph::Integrator::leapfrog;
  cfg.cfl = 0.25 * stable_cfl(cfg);
  const System S(cfg);
  const sph::TwoFields F = S.fields();
  const std::size_t N = cfg.n;
  const double Z = cfg.rho * S.c;  // impedance: ρc·v is a stress
  Vec v(N), sigma(N), w(N);         // w_I = √(cell_I / mean cell): the energy's weights
  for (std::size_t I = 0; I < N; ++I)
    w[I] = std::sqrt((S.x[std::min(I + 1, N - 1)] - S.x[I == 0 ? 0 : I - 1]) / (2 * spacing(cfg)));
  const auto M = [&](const Vec& in, Vec& out) {
    for (std::size_t I = 0; I < N; ++I) {
      v[I] = in[I] / (Z * w[I]);
      sigma[I] = in[N + I] / w[I];
    }
    v.back() = 0;
    sigma[0] = 0;
    sph::step(cfg.integrator, F, 0, S.dt, v, sigma);
    out.resize(2 * N);
    for (std::size_t I = 0; I < N; ++I) {
      out[I] = Z * w[I] * v[I];
      out[N + I] = w[I] * sigma[I];
    }
  };
  const int iterations = int(std::ceil(transits * cfg.L / (2 * S.dt * S.c)));  // M twice per iteration
  return std::log(methods::spectral_radius(M, 2 * N, std::max(iterations, 10))) / S.dt;
}

// max Re λ [1/s] exactly (to round-off), from every eigenvalue of the assembled 2n × 2n
// operator (eigen::eigenvalues, about 80 n³ operations and 32 n² bytes): no run length to choose,
// so a slow growth is seen as surely as a fast one. The map uses it up to n = max_exact_n (bar.hpp).
inline double max_growth_rate_exact(Config cfg) {
  cfg.p0 = 0;
  cfg.integrator = sph::Integrator::leapfrog;
  const System S(cfg);
  const std::size_t m = 2 * cfg.n;
  const auto A = linear_rhs(S);
  std::vector<double> dense(m * m);
  Vec e(m, 0), column;
  for (std::size_t j = 0; j < m; ++j) {  // column j of A is A e_j
    e[j] = 1;
    A(e, column);
    e[j] = 0;
    for (std::size_t i = 0; i < m; ++i) dense[i * m + j] = column[i];
  }
  return eigen::max_real_part(dense, m);
}

}  // namespace bar
