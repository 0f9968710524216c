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

inline double minmod(double a, double b) { return a * b <= 0 ? 0 : std::abs(a) < std::abs(b) ? a : b; }
inline double slope(Limiter L, double sm, double sp, double central) {
  switch (L) {
    case Limiter::minmod: return minmod(sm, sp);
    case Limiter::vanleer: return sm * sp <= 0 ? 0 : 2 * sm * sp / (sm + sp);
    case Limiter::mc: return minmod(central, minmod(2 * sm, 2 * sp));
    case Limiter::superbee: {
      const double s1 = minmod(2 * sm, sp), s2 = minmod(sm, 2 * sp);
      return std::abs(s1) > std::abs(s2) ? s1 : s2;
    }
    case Limiter::none: return 0;
  }
  return 0;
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
    if (x.size() < 3) throw std::invalid_argument("riemann: needs at least 3 particles");
  }

  // The face states σ*, v* (N + 1 faces: 0 at x_1, I + 1 between I and I + 1, N at x_N), and the
  // rates; power, when given, receives −σ*_0 v*_0, the work of p at x = 0 per unit time.
  void rates(double t, const Vec& v, const Vec& sigma, Vec& v_dot, Vec& sigma_dot, double* power = nullptr) const {
    const std::size_t N = x.size();
    thread_local Vec a, b, sa, sb, fs, fv;
    a.resize(N), b.resize(N), sa.assign(N, 0), sb.assign(N, 0), fs.resize(N + 1), fv.resize(N + 1);
    // (primitive: a and b hold σ and Z v while their slopes are limited)
    for (std::size_t I = 0; I < N; ++I)
      a[I] = primitive ? sigma[I] : sigma[I] - Z * v[I], b[I] = primitive ? Z * v[I] : sigma[I] + Z * v[I];
    for (std::size_t I = 1; I + 1 < N; ++I) {
      const double dl = x[I] - x[I - 1], dr = x[I + 1] - x[I], dc = x[I + 1] - x[I - 1];
      sa[I] = slope(limiter, (a[I] - a[I - 1]) / dl, (a[I + 1] - a[I]) / dr, (a[I + 1] - a[I - 1]) / dc);
      sb[I] = slope(limiter, (b[I] - b[I - 1]) / dl, (b[I + 1] - b[I]) / dr, (b[I + 1] - b[I - 1]) / dc);
    }
    for (std::size_t I = 0; I + 1 < N; ++I) {  // the face between I and I + 1, at their midpoint
      const double X = 0.5 * (x[I] + x[I + 1]);
      double aL = a[I] + sa[I] * (X - x[I]);          // a, carried right: from the left
      double bR = b[I + 1] + sb[I + 1] * (X - x[I + 1]);  // b, carried left: from the right
      if (primitive) {  // σ and Zv on each side, then a from the left state and b from the right
        const double sL = a[I] + sa[I] * (X - x[I]), zL = b[I] + sb[I] * (X - x[I]);
        const double sR = a[I + 1] + sa[I + 1] * (X - x[I + 1]), zR = b[I + 1] + sb[I + 1] * (X - x[I + 1]);
        aL = sL - zL, bR = sR + zR;
      }
      fs[I + 1] = 0.5 * (aL + bR), fv[I + 1] = (bR - aL) / (2 * Z);
    }
    const double p0 = p(t), b1 = sigma[0] + Z * v[0], aN = sigma[N - 1] - Z * v[N - 1];
    fs[0] = p0, fv[0] = (b1 - p0) / Z;  // x = 0: σ prescribed, b arrives from the bar
    fs[N] = aN, fv[N] = 0;              // x = L: fixed, a arrives from the bar
    v_dot.resize(N), sigma_dot.resize(N);
    for (std::size_t I = 0; I < N; ++I) {
      v_dot[I] = (fs[I + 1] - fs[I]) / (rho * H[I]);
      sigma_dot[I] = E * (fv[I + 1] - fv[I]) / H[I];
    }
    if (power) *power = -fs[0] * fv[0];
  }

  // One step of the three-stage SSP Runge–Kutta method from t (Shu and Osher):
  //   u1 = u + Δt L(u, t),  u2 = ¾u + ¼(u1 + Δt L(u1, t + Δt)),  u = ⅓u + ⅔(u2 + Δt L(u2, t + Δt/2)).
  // work, when given, gains the work of p over the step by the method's own quadrature of the
  // stages' powers, Δt (P_0 + P_1 + 4 P_2)/6.
  void step(double t, double dt, Vec& v, Vec& sigma, double* work = nullptr) const {
    const std::size_t N = x.size();
    thread_local Vec v1, s1, v2, s2, dv, ds;
    double P0 = 0, P1 = 0, P2 = 0;
    rates(t, v, sigma, dv, ds, &P0);
    v1.resize(N), s1.resize(N);
    for (std::size_t I = 0; I < N; ++I) v1[I] = v[I] + dt * dv[I], s1[I] = sigma[I] + dt * ds[I];
    rates(t + dt, v1, s1, dv, ds, &P1);
    v2.resize(N), s2.resize(N);
    for (std::size_t I = 0; I < N; ++I)
      v2[I] = 0.75 * v[I] + 0.25 * (v1[I] + dt * dv[I]), s2[I] = 0.75 * sigma[I] + 0.25 * (s1[I] + dt * ds[I]);
    rates(t + dt / 2, v2, s2, dv, ds, &P2);
    for (std::size_t I = 0; I < N; ++I)
      v[I] = (v[I] + 2 * (v2[I] + dt * dv[I])) / 3, sigma[I] = (sigma[I] + 2 * (s2[I] + dt * ds[I])) / 3;
    if (work) *work += dt * (P0 + P1 + 4 * P2) / 6;
  }

  // The energy ½ Σ H (ρv² + σ²/E) [J per unit area].
  double energy(const Vec& v, const Vec& sigma) const {
    double e = 0;
    for (std::size_t I = 0; I < x.size(); ++I) e += 0.5 * H[I] * (rho * v[I] * v[I] + sigma[I] * sigma[I] / E);
    return e;
  }
};

}  // namespace riemann
