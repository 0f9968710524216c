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
// midpoints, x_1 and x_N the outer faces), with Z = ρc the impedance. It is a finite-volume
// scheme on those cells: a particle's value is its cell's average, which belongs to the cell's
// centre x̄_I (the midpoint of its faces; on a jittered layout not the particle), and that is
// where bar::run reads it (the probe, the snapshots: Result::x).
//   characteristic variables  a = σ − Z v (carried right at speed c), b = σ + Z v (left);
//   each reconstructed linearly in its cell, q(x) = q_I + s_I (x − x̄_I), the slope s_I limited
//   from the two one-sided slopes s⁻ = (q_I − q_{I−1})/(x̄_I − x̄_{I−1}) and s⁺ likewise:
//     minmod     the smaller of s⁻, s⁺ in size when they agree in sign, else 0;
//     vanleer    2 s⁻ s⁺ / (s⁻ + s⁺) when they agree, else 0 (their harmonic mean);
//     mc         minmod of the central slope (s⁻ + s⁺)/2, 2s⁻ and 2s⁺;
//     superbee   the larger of minmod(2s⁻, s⁺) and minmod(s⁻, 2s⁺) (the most compressive);
//   (slope 0 in the two end cells). At a face between I and I + 1 the exact acoustic Riemann
//   solution takes a from the left and b from the right:
//     σ* = (a_left + b_right)/2,   v* = (b_right − a_left)/(2Z);
//   at x = 0, σ* = p(t) (the applied stress) and b from the first cell: v* = (b_1 − p)/Z;
//   at x = L, v* = 0 (fixed) and a from the last cell: σ* = a_N. Then, in conservation form,
//     H_I v̇_I = (σ*_{I+½} − σ*_{I−½}) / ρ,   H_I σ̇_I = E (v*_{I+½} − v*_{I−½}),
//   marched in one pass a step (MUSCL–Hancock, see step: each face takes its values half a step
//   upstream, which makes the one pass second order in time).
// Energy: first order (no reconstruction), summation by parts gives exactly
//   d/dt ½ Σ H (ρv² + σ²/E) = −σ*_0 v*_0 (the work of p at x = 0) − Σ_faces (Δa² + Δb²)/(4Z)
//                              − (σ_1 − p)²/Z − Z v_N²,
// Δa, Δb the jumps of a and b between the two particles of a face, the last two the jumps
// between the end particles and their boundary data: upwinding dissipates jumps and nothing
// else (tests/test_riemann.cpp checks the identity). With a reconstruction the faces see
// smaller jumps, so it dissipates less; the limiter, not that identity, keeps it stable, and on
// the square pulse every step removes energy on every layout measured, but with superbee
// (docs/findings-record.md, finding 9: also where a smooth wave on a graded layout gains 2e-8 of the
// work in a step). Why the centres: reconstructed about the particle instead, a cell's
// reconstruction no longer averages to its value, and on jittered layouts (0.3 and more) a
// compressive limiter then made steps that gained energy, up to 3e-5 of the work done in one
// step; read at the particles instead of the centres, the same averages are first order.
#pragma once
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

// The scheme on fixed particles (the pass that makes a step, in tiles, is in riemann.cpp).
// primitive: limit σ and v themselves instead of a and b (the faces still solve the same Riemann
// problem) — the wrong variables, kept to show why: a front carries a jump in both σ and v, tied
// by σ = ∓Zv; limited apart, each slope is cut where the other's is not, and the pair a face sees
// is no longer one wave (docs/findings-record.md, finding 9, measures the overshoot that makes).
struct Acoustic {
  Vec x, H;            // positions and cells [m]
  double rho, E, Z, c; // density, Young's modulus, impedance ρc, wave speed
  Limiter limiter;
  bool primitive = false;
  std::function<double(double)> p;  // the stress applied at x = 0 at time t [Pa]
  Vec centre;                       // the cells' centres x̄_I, where their values belong [m]

  Acoustic(const Vec& positions, double rho_, double E_, Limiter L, std::function<double(double)> p_);

  // The semi-discrete rates at t (the faces' values at the faces themselves, no step taken: the
  // limit Δt → 0 of step's, with both ends explicit); power, when given, receives −σ*_0 v*_0,
  // the work of p at x = 0 per unit time.
  void rates(double t, const Vec& v, const Vec& sigma, Vec& v_dot, Vec& sigma_dot, double* power = nullptr) const;

  // What a step reports of itself, so that the ledger and the amplitude test need no pass of
  // their own: the change of the energy ½ Σ H (ρv² + σ²/E) over the step, summed from the faces
  // (riemann.cpp, advance: H·ν = c·Δt, so no cell width enters the sum), and the largest |σ| after
  // it (nan if one is not finite).
  struct Tally {
    double energy_change = 0, sigma_max = 0;
    double power = 0;  // −σ*_0 v*_0 at the half step: the power of p at x = 0
  };

  // One step from t to t + Δt, in one pass, in place (the MUSCL–Hancock form of Godunov's method;
  // van Leer 1979, Toro's book, ch. 14). In the characteristic variables the bar is two
  // advections, a to the right and b to the left at speed c, coupled only at the ends, so a face
  // receives over the step the average of what crosses it, which for the linear reconstruction is
  // its value half a step upstream: at x_face − c·Δt/2 for a, x_face + c·Δt/2 for b. That is the
  // reconstruction of the rates with each face's distance from the centre, H/2, shortened by
  // c·Δt/2, and p taken at the half step: second order in space and time from one evaluation of
  // the faces, where a method of lines needs a Runge–Kutta stage per order (SSP-RK3 on the rates:
  // three times the work, and a larger error on every layout; docs/findings-record.md, finding 9).
  // The two end cells are half cells, not reconstructed; at a graded layout's ends c·Δt exceeds
  // them (ν = 1.19 at the default step), past forward Euler's bound for upwinding, so each end
  // cell takes its own outflow implicitly (backward Euler), which is stable and dissipative for
  // any ν, and conservative: the face passes on the value the cell ends with.
  // work, when given, gains the work of p over the step, −Δt σ*_0 v*_0 at the half step.
  void step(double t, double dt, Vec& v, Vec& sigma, double* work = nullptr, Tally* tally = nullptr) const;

  // Several steps in one sweep of the state (at most most_steps; riemann.cpp, Pass): the same bits as
  // that many calls of step, for a fraction of the memory traffic. Step k starts at t[k] (the
  // caller's clock: t[k] = t[0] + k·Δt in floating point is not (n + k)·Δt); work[k] and tally[k]
  // are step k's; between, σ at the watched particles at each level between the steps (bar::run:
  // the probe's two particles), between.sigma[k] after step k.
  static constexpr std::size_t most_steps = 4;
  struct Watch {
    std::size_t count = 0, at[3] = {};
    double sigma[most_steps - 1][3] = {};
  };
  void steps(const double t[], double dt, std::size_t K, Vec& v, Vec& sigma, double work[], Tally tally[],
             Watch& between) const;

  // The energy ½ Σ H (ρv² + σ²/E) [J per unit area].
  double energy(const Vec& v, const Vec& sigma) const {
    double e = 0;
    for (std::size_t I = 0; I < x.size(); ++I) e += 0.5 * H[I] * (rho * v[I] * v[I] + sigma[I] * sigma[I] / E);
    return e;
  }

 private:
  // Padded for the tiles: share_pad[J + 1] = H_J/(H_{J−1} + H_J) for J = 1 … N − 1 (the face
  // between J − 1 and J), 0 for J ≤ 0 and 1 for J ≥ N; inv_H[J + 1] = 1/H_J for J = 0 … N − 1,
  // 0 elsewhere.
  Vec share_pad, inv_H;
  template <Limiter, bool, bool>
  friend struct Pass;  // the pass (riemann.cpp), which reads them
};

}  // namespace riemann
