// spectrum.hpp — the stability of the two scenes (docs/stability.md): the semi-discrete
// operators with zero boundary data as linear maps, their spectral radius and largest growth
// rate, the time-step limits that follow, and the words a run says when it grew anyway.
//
// An explicit update is stable while Δt·λ lies inside the integrator's stability region for
// every eigenvalue λ of the assembled operator: on the imaginary axis up to |Δt·λ| ≤ 2 for
// symplectic Euler and leapfrog (the bar, λ = ±iω), on the negative real axis up to 2 for
// forward Euler (the rod). A λ with positive real part grows whatever Δt is.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "bar.hpp"
#include "examples/support/dense_eigen.hpp"
#include "rod.hpp"
#include "sph.hpp"

namespace bar {

// The linear right-hand side with zero boundary data on the state
// (v, σ) (2n unknowns), rows of the prescribed values (σ_1, v_N) zero: its eigenvalues are ±iω
// for a bounded scheme, and symplectic Euler and leapfrog are stable while Δt·ω_max < 2.
inline std::function<void(const Vec&, Vec&)> linear_rhs(const System& S) {
  return [&S](const Vec& in, Vec& out) {
    const std::size_t N = S.x.size();
    thread_local Vec v, sigma;
    v.assign(in.begin(), in.begin() + long(N));
    sigma.assign(in.begin() + long(N), in.end());
    // prescribed values carry no unknown
    v.back() = 0;
    sigma[0] = 0;
    out.assign(2 * N, 0);
    thread_local Vec d;
    d.assign(N, 0);
    S.A_v.apply_add(sigma, d, 1);
    std::copy(d.begin(), d.end() - 1, out.begin());
    d.assign(N, 0);
    S.A_sigma.apply_add(v, d, 1);
    std::copy(d.begin() + 1, d.end(), out.begin() + long(N) + 1);
  };
}

// The largest c·Δt/Δx at which symplectic Euler and leapfrog stay bounded, 2c/(ω_max Δx), ω_max
// by power iteration (meaningful when the eigenvalues are imaginary); forward Euler has none: 0.
// safe_cfl is the same from the Gershgorin bound: never above the true limit, and cheap.
inline double stable_cfl(const System& S) {
  if (S.cfg.integrator == sph::Integrator::euler) return 0;
  return 2 * S.c / (methods::spectral_radius(linear_rhs(S), 2 * S.cfg.n) * spacing(S.cfg));
}
inline double stable_cfl(const Config& cfg) { return stable_cfl(System(cfg)); }
inline double safe_cfl(const System& S) {
  return S.cfg.integrator == sph::Integrator::euler ? 0 : 2 * S.c / (S.omega_bound * spacing(S.cfg));
}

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
// so a slow growth is seen as surely as a fast one. The map uses it up to n = max_exact_n.
constexpr std::size_t max_exact_n = 600;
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

// The likely reason a run grew, in words a user can act on.
inline std::string blowup_cause(const Config& cfg) {
  if (cfg.integrator == sph::Integrator::euler)
    return "forward Euler is unstable on an undamped wave for any dt; use --integrator symplectic or leapfrog";
  const double limit = stable_cfl(cfg);
  char buf[200];
  std::snprintf(buf, sizeof buf, "dt above the stability limit c*dt/dx <= %.4g (dt*omega_max <= 2) at h/dx = %g; lower --cfl",
                limit, cfg.h_ratio);
  if (cfg.cfl > limit) return buf;
  if (cfg.boundary == Boundary::paper)
    return "the paper's one-sided end rows give eigenvalues with positive real part for h/dx > 1, a growth no dt "
           "removes; use --boundary ghost (or --h-ratio 1)";
  if (!cfg.layout.uniform() && !methods::own_ends(cfg.method))
    return "on an irregular layout (" + cfg.layout.describe() + ") method " + cfg.method +
           " loses summation by parts: the operator has eigenvalues with positive real part, a growth no dt "
           "removes; use --method sbp";
  if (cfg.cfl > 0.99 * limit)
    return "dt at the stability limit, which power iteration over-estimates slightly; lower --cfl";
  return "growth with a stable integrator, a dt below the limit and ghost boundaries: not expected";
}

}  // namespace bar

namespace rod {

// The linear right-hand side with zero boundary data: Ṫ = κ D2 T on the n particles, zero rows
// for the prescribed values. Its eigenvalues λ are the decay rates; forward Euler is stable for
// Δt·|λ| ≤ 2 when they are real and negative.
inline std::function<void(const Vec&, Vec&)> linear_rhs(const System& S) {
  return [&S](const Vec& in, Vec& out) {
    thread_local Vec T;
    T = in;
    T[0] = 0;  // the prescribed values carry no unknown
    if (S.cfg.ends == Case::both_hot) T.back() = 0;
    S.K.apply(T, out, 0, 0);
    out[0] = 0;
    if (S.cfg.ends == Case::both_hot) out.back() = 0;
  };
}
// The largest stable forward-Euler step 2/ρ(κ D2) [s], ρ by methods::spectral_radius; and a step
// that is never above it, 2/(the Gershgorin bound of κ D2), for estimates made in advance.
inline double dt_stable(const System& S) { return 2 / methods::spectral_radius(linear_rhs(S), S.cfg.n); }
inline double dt_stable(const Config& cfg) { return dt_stable(System(cfg)); }
inline double dt_safe(const System& S) { return 2 / methods::gershgorin_bound(S.K); }

// The likely reason a run grew, in words a user can act on.
inline std::string blowup_cause(const Config& cfg) {
  if (cfg.integrator == sph::Integrator::leapfrog)
    return "leapfrog (Richardson's two-step scheme) is unstable for diffusion at any dt; use --integrator euler";
  if (cfg.dt_factor > 1)
    return "dt above the stability limit 2/rho(kappa*D2) of forward Euler; lower --dt-factor below 1";
  if (cfg.dt_factor > 0.99)
    return "dt at the stability limit: rho(kappa*D2) comes from power iteration, which comes out slightly low "
           "(docs/stability.md), so the limit is slightly over-estimated; lower --dt-factor to 0.99 or less";
  return "growth below the forward-Euler limit: eigenvalues of kappa*D2 that are not real and negative";
}

inline Result run(const Config& cfg) {
  const System S(cfg);
  return run(S, dt_stable(S));
}

}  // namespace rod
