// riemann.hpp — the bar of Eq. 13 with an upwind flux between neighbouring particles: the exact
// Riemann solution of linear acoustics at each face, fed by a limited linear reconstruction of
// the characteristic variables (fig4_stress_wave --method riemann; docs/findings.md, finding 9).
//
// Why: a discontinuous pulse makes every centred operator ring (dispersion, finding 8), and a
// linear remedy cannot remove the ringing without smearing the front (Godunov: a linear scheme
// that makes no new extrema is first order). A Riemann flux between particles is the particle
// form of Godunov's method (Inutsuka 2002; for solids Lee, Gil, Ghavamian and Bonet 2019), and
// a limited reconstruction keeps it second order where the solution is smooth.
//
// The scheme on the particles x_I and their cells H_I (the cells of sph::Particles: faces at the
// midpoints, x_1 and x_N the outer faces), with Z = ρc the impedance:
//   characteristic variables  a = σ − Z v (carried right at speed c), b = σ + Z v (left);
//   each reconstructed linearly in its cell, q(x) = q_I + s_I (x − x_I), the slope s_I limited
//   from the two one-sided slopes s⁻ = (q_I − q_{I−1})/(x_I − x_{I−1}) and s⁺ likewise:
//     minmod     the smaller of s⁻, s⁺ in size when they agree in sign, else 0;
//     vanleer    2 s⁻ s⁺ / (s⁻ + s⁺) when they agree, else 0 (their harmonic mean);
//     mc         minmod of the central slope (q_{I+1} − q_{I−1})/(x_{I+1} − x_{I−1}), 2s⁻, 2s⁺;
//     superbee   the larger of minmod(2s⁻, s⁺) and minmod(s⁻, 2s⁺) (the most compressive);
//   (slope 0 in the two end cells). At a face between I and I + 1 the exact acoustic Riemann
//   solution takes a from the left and b from the right:
//     σ* = (a_left + b_right)/2,   v* = (b_right − a_left)/(2Z);
//   at x = 0, σ* = p(t) (the applied stress) and b from the first cell: v* = (b_1 − p)/Z;
//   at x = L, v* = 0 (fixed) and a from the last cell: σ* = a_N. Then, in conservation form,
//     H_I v̇_I = (σ*_{I+½} − σ*_{I−½}) / ρ,   H_I σ̇_I = E (v*_{I+½} − v*_{I−½}),
//   marched by the three-stage strong-stability-preserving Runge–Kutta method (Shu and Osher),
//   which keeps the limiter's no-new-extrema property of a forward Euler step up to the same Δt.
// Energy: first order (no reconstruction), summation by parts gives exactly
//   d/dt ½ Σ H (ρv² + σ²/E) = −σ*_0 v*_0 (the work of p at x = 0) − Σ_faces (Δa² + Δb²)/(4Z)
//                              − (σ_1 − p)²/Z − Z v_N²,
// Δa, Δb the jumps of a and b between the two particles of a face, the last two the jumps
// between the end particles and their boundary data: upwinding dissipates jumps and nothing
// else (tests/test_riemann.cpp checks the identity). With a reconstruction the faces see
// smaller jumps, so it dissipates less; the limiter, not that identity, keeps it stable.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph.hpp"

namespace riemann {

using sph::Vec;

enum class Limiter { minmod, vanleer, mc, superbee, none };  // none: first order (slopes 0)
inline Limiter limiter_named(const std::string& s) {
  if (s == "minmod") return Limiter::minmod;
  if (s == "vanleer") return Limiter::vanleer;
  if (s == "mc") return Limiter::mc;
  if (s == "superbee") return Limiter::superbee;
  if (s == "none") return Limiter::none;
  throw std::invalid_argument("unknown limiter '" + s + "' (minmod, vanleer, mc, superbee, none)");
}

// The limiters, as compile-time choices (the per-particle loop below is instantiated for each).
// minmod(a, b) written without branches: ½(sign a + sign b)·min(|a|, |b|).
inline double minmod(double a, double b) { return 0.5 * (std::copysign(1.0, a) + std::copysign(1.0, b)) * std::min(std::abs(a), std::abs(b)); }
template <Limiter L>
inline double slope(double sm, double sp, double central) {
  if constexpr (L == Limiter::minmod) return minmod(sm, sp);
  if constexpr (L == Limiter::vanleer) return sm * sp > 0 ? 2 * sm * sp / (sm + sp) : 0.0;
  if constexpr (L == Limiter::mc) return minmod(central, minmod(2 * sm, 2 * sp));
  if constexpr (L == Limiter::superbee) {
    const double s1 = minmod(2 * sm, sp), s2 = minmod(sm, 2 * sp);
    return std::abs(s1) > std::abs(s2) ? s1 : s2;
  }
  return 0.0;  // none
}

// The semi-discrete scheme on fixed particles. primitive: limit σ and v themselves instead of
// a and b (the faces still solve the same Riemann problem) — the wrong variables, kept to show
// why: a front carries a jump in both σ and v, tied by σ = ∓Zv; limited apart, each slope is
// cut where the other's is not, and the pair a face sees is no longer one wave (docs/findings.md,
// finding 9, measures the overshoot that makes).
struct Acoustic {
  Vec x, H;            // positions and cells [m]
  double rho, E, Z;    // density, Young's modulus, impedance ρc
  Limiter limiter;
  bool primitive = false;
  std::function<double(double)> p;  // the stress applied at x = 0 at time t [Pa]

  Acoustic(const Vec& positions, double rho_, double E_, Limiter L, std::function<double(double)> p_)
      : x(positions), H(sph::Particles(positions, 1).dx), rho(rho_), E(E_), Z(std::sqrt(rho_ * E_)), limiter(L),
        p(std::move(p_)) {
    const std::size_t N = x.size();
    if (N < 3) throw std::invalid_argument("riemann: needs at least 3 particles");
    // The geometry the passes need, once (padded with zeros beyond the ends, see pass): inverse
    // gaps and inverse two-gap spans for the slopes, half gaps (a face at a midpoint lies half a
    // gap from both particles), the rates' factors.
    gap_pad.assign(N + 4, 0), span_pad.assign(N + 4, 0), half_pad.assign(N + 2, 0), kv.resize(N), ks.resize(N);
    for (std::size_t J = 1; J < N; ++J) gap_pad[J + 1] = 1 / (x[J] - x[J - 1]), half_pad[J] = (x[J] - x[J - 1]) / 2;
    for (std::size_t J = 1; J + 1 < N; ++J) span_pad[J + 1] = 1 / (x[J + 1] - x[J - 1]);
    for (std::size_t I = 0; I < N; ++I) kv[I] = 1 / (rho * H[I]), ks[I] = E / H[I];
  }

  // The rates at t (the faces: 0 at x_1, I + 1 between I and I + 1, N at x_N, each solved as it
  // is reached, in one pass); power, when given, receives −σ*_0 v*_0, the work of p at x = 0 per
  // unit time.
  void rates(double t, const Vec& v, const Vec& sigma, Vec& v_dot, Vec& sigma_dot, double* power = nullptr) const {
    v_dot.resize(x.size()), sigma_dot.resize(x.size());
    stage(t, v, sigma, {nullptr, nullptr, 0, 1, 0}, v_dot, sigma_dot, power);  // out = L(w)
  }

  // One step of the three-stage SSP Runge–Kutta method from t (Shu and Osher):
  //   u1 = u + Δt L(u, t),  u2 = ¾u + ¼(u1 + Δt L(u1, t + Δt)),  u = ⅓u + ⅔(u2 + Δt L(u2, t + Δt/2)).
  // work, when given, gains the work of p over the step by the method's own quadrature of the
  // stages' powers, Δt (P_0 + P_1 + 4 P_2)/6.
  // Each stage is one pass that writes its result directly (no rate arrays: the state is read
  // and written once a stage, which is what the time of a large run is made of).
  void step(double t, double dt, Vec& v, Vec& sigma, double* work = nullptr) const {
    const std::size_t N = x.size();
    thread_local Vec v1, s1, v2, s2;
    v1.resize(N), s1.resize(N), v2.resize(N), s2.resize(N);
    double P0 = 0, P1 = 0, P2 = 0;
    stage(t, v, sigma, {nullptr, nullptr, 0, 1, dt}, v1, s1, &P0);                       // u1
    stage(t + dt, v1, s1, {&v, &sigma, 0.75, 0.25, dt}, v2, s2, &P1);                    // u2
    stage(t + dt / 2, v2, s2, {&v, &sigma, 1.0 / 3, 2.0 / 3, dt}, v1, s1, &P2);          // u, into u1's
    v.swap(v1), sigma.swap(s1);  // storage (no pass reads and writes one array), then swapped in
    if (work) *work += dt * (P0 + P1 + 4 * P2) / 6;
  }

  // The energy ½ Σ H (ρv² + σ²/E) [J per unit area].
  double energy(const Vec& v, const Vec& sigma) const {
    double e = 0;
    for (std::size_t I = 0; I < x.size(); ++I) e += 0.5 * H[I] * (rho * v[I] * v[I] + sigma[I] * sigma[I] / E);
    return e;
  }

 private:
  Vec kv, ks;  // 1/(ρ H_I), E/H_I
  // Padded for the tiles: gap_pad[J + 1] = 1/(x_J − x_{J−1}) for J = 1 … N − 1, and 0 for
  // J ≤ 0 and J ≥ N; span_pad[J + 1] = 1/(x_{J+1} − x_{J−1}) for J = 1 … N − 2, else 0;
  // half_pad[f] = (x_f − x_{f−1})/2 for the faces f = 1 … N − 1, 0 at f = 0 and N (with room
  // for the last tile).
  Vec gap_pad, span_pad, half_pad;

  // What a pass writes: out = c0·u + c1·(w + dt·L(w)) (u null: c0 is 0), or L(w) itself when dt is
  // 0 (rates). out is neither u nor w (the loops take it as not aliased).
  struct Out {
    const Vec *u_v, *u_s;
    double c0, c1, dt;
  };
  void stage(double t, const Vec& v, const Vec& sigma, const Out& o, Vec& out_v, Vec& out_s, double* power) const {
    const double p0 = p(t);
    if (power) *power = -p0 * (sigma[0] + Z * v[0] - p0) / Z;
    switch (limiter) {
      case Limiter::minmod: return primitive ? pass<Limiter::minmod, true>(p0, v, sigma, o, out_v, out_s)
                                             : pass<Limiter::minmod, false>(p0, v, sigma, o, out_v, out_s);
      case Limiter::vanleer: return primitive ? pass<Limiter::vanleer, true>(p0, v, sigma, o, out_v, out_s)
                                              : pass<Limiter::vanleer, false>(p0, v, sigma, o, out_v, out_s);
      case Limiter::mc: return primitive ? pass<Limiter::mc, true>(p0, v, sigma, o, out_v, out_s)
                                         : pass<Limiter::mc, false>(p0, v, sigma, o, out_v, out_s);
      case Limiter::superbee: return primitive ? pass<Limiter::superbee, true>(p0, v, sigma, o, out_v, out_s)
                                               : pass<Limiter::superbee, false>(p0, v, sigma, o, out_v, out_s);
      case Limiter::none: return pass<Limiter::none, false>(p0, v, sigma, o, out_v, out_s);
    }
  }

  // One stage, in tiles of T particles so that the work stays in the cache and each loop below
  // runs over contiguous arrays with no dependence from one particle to the next (the compiler
  // vectorizes them): the characteristic variables a, b of the tile and two beyond each side,
  // their limited slopes, the faces, then each particle's rates. The end cells get slope 0 and
  // the boundary faces their Riemann states from zero-padded geometry (an inverse gap of 0 beyond
  // the ends makes both one-sided slopes 0, so every limiter returns 0), with no branch per particle.
  // prim: the slopes of σ and Zv instead of a and b (the comparison of the banner).
  template <Limiter L, bool prim>
  void pass(double p0, const Vec& v, const Vec& sigma, const Out& o, Vec& out_v, Vec& out_s) const {
    const std::size_t N = x.size();
    constexpr std::size_t T = 512;
    thread_local Vec ta, tb, sa, sb, fs, fv;
    ta.resize(T + 4), tb.resize(T + 4), sa.resize(T + 2), sb.resize(T + 2), fs.resize(T + 1), fv.resize(T + 1);
    const double half_over_Z = 0.5 / Z;
    for (std::size_t I0 = 0; I0 < N; I0 += T) {
      const std::size_t n = std::min(N, I0 + T) - I0;
      // a, b at J = I0 − 2 … I0 + n + 1 (local m = J − I0 + 2), zero outside the bar: the
      // entries inside in one contiguous loop, those beyond an end set apart
      double* __restrict A = ta.data();
      double* __restrict B = tb.data();
      const std::size_t m0 = I0 >= 2 ? 0 : 2 - I0, m1 = std::min(n + 4, N + 2 - I0);  // J in [0, N)
      for (std::size_t m = 0; m < m0; ++m) A[m] = B[m] = 0;
      for (std::size_t m = m1; m < n + 4; ++m) A[m] = B[m] = 0;
      const double* sg = sigma.data() + (I0 + m0 - 2);
      const double* vv = v.data() + (I0 + m0 - 2);
      for (std::size_t m = 0; m < m1 - m0; ++m) {
        const double sj = sg[m], zv = Z * vv[m];
        A[m0 + m] = prim ? sj : sj - zv, B[m0 + m] = prim ? zv : sj + zv;
      }
      // slopes at J = I0 − 1 … I0 + n (local k = J − I0 + 1), from a at J − 1, J, J + 1
      const double* gl = &gap_pad[I0];      // 1/(x_J − x_{J−1}), padded: index J − I0 + 1 ↔ gap_pad[J + 1]
      const double* gr = &gap_pad[I0 + 1];  // 1/(x_{J+1} − x_J)
      const double* gc = &span_pad[I0];     // 1/(x_{J+1} − x_{J−1})
      double* __restrict SA = sa.data();
      double* __restrict SB = sb.data();
      for (std::size_t k = 0; k < n + 2; ++k) {
        SA[k] = slope<L>((A[k + 1] - A[k]) * gl[k], (A[k + 2] - A[k + 1]) * gr[k], (A[k + 2] - A[k]) * gc[k]);
        SB[k] = slope<L>((B[k + 1] - B[k]) * gl[k], (B[k + 2] - B[k + 1]) * gr[k], (B[k + 2] - B[k]) * gc[k]);
      }
      // faces f = I0 … I0 + n (local q), between particles f − 1 (local k = q, m = q + 1) and f
      double* FS = fs.data();
      double* FV = fv.data();
      faces<prim>(n, A, B, SA, SB, &half_pad[I0], half_over_Z, FS, FV);
      if (I0 == 0) FS[0] = p0, FV[0] = (sigma[0] + Z * v[0] - p0) / Z;  // x = 0: σ = p, b from the bar
      if (I0 + n == N) FS[n] = sigma[N - 1] - Z * v[N - 1], FV[n] = 0;  // x = L: v = 0, a from the bar
      // the rates, and what the stage writes
      if (o.dt == 0) {
        rates_of(n, FS, &kv[I0], &out_v[I0]);
        rates_of(n, FV, &ks[I0], &out_s[I0]);
      } else {
        const double* uv = o.u_v ? &(*o.u_v)[I0] : nullptr;
        const double* us = o.u_s ? &(*o.u_s)[I0] : nullptr;
        update(n, uv, &v[I0], FS, &kv[I0], o, &out_v[I0]);
        update(n, us, &sigma[I0], FV, &ks[I0], o, &out_s[I0]);
      }
    }
  }

  // The loops of a tile that read several arrays and write others, as functions of their own:
  // restrict on parameters (unlike on local pointers) tells the compiler the arrays do not
  // overlap, so it vectorizes them without run-time overlap tests (it allows ten; the faces
  // would need more, and ran scalar).
  // The faces q = 0 … n: aL from the cell on the left, bR from the one on the right.
  template <bool prim>
  static void faces(std::size_t n, const double* __restrict A, const double* __restrict B,
                    const double* __restrict SA, const double* __restrict SB, const double* __restrict hg,
                    double half_over_Z, double* __restrict FS, double* __restrict FV) {
    for (std::size_t q = 0; q <= n; ++q) {
      double aL = A[q + 1] + SA[q] * hg[q], bR = B[q + 2] - SB[q + 1] * hg[q];
      if (prim) {
        aL = (A[q + 1] + SA[q] * hg[q]) - (B[q + 1] + SB[q] * hg[q]);
        bR = (A[q + 2] - SA[q + 1] * hg[q]) + (B[q + 2] - SB[q + 1] * hg[q]);
      }
      FS[q] = 0.5 * (aL + bR);
      FV[q] = (bR - aL) * half_over_Z;
    }
  }
  // The rate of each particle from its two faces, out_q = (F_{q+1} − F_q)·k_q.
  static void rates_of(std::size_t n, const double* __restrict F, const double* __restrict k, double* __restrict out) {
    for (std::size_t q = 0; q < n; ++q) out[q] = (F[q + 1] - F[q]) * k[q];
  }
  // What a stage writes, out = c0·u + c1·(w + Δt·rate) (u null: no c0 term).
  static void update(std::size_t n, const double* __restrict u, const double* __restrict w, const double* __restrict F,
                     const double* __restrict k, const Out& o, double* __restrict out) {
    const double c0 = o.c0, c1 = o.c1, dt = o.dt;
    if (u)
      for (std::size_t q = 0; q < n; ++q) out[q] = c0 * u[q] + c1 * (w[q] + dt * ((F[q + 1] - F[q]) * k[q]));
    else
      for (std::size_t q = 0; q < n; ++q) out[q] = c1 * (w[q] + dt * ((F[q + 1] - F[q]) * k[q]));
  }
};

}  // namespace riemann
