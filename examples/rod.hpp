// rod.hpp — heat conduction in a rod, Sec. 5.2 and Fig. 5 of the paper.
//
//   Eq. 16  Ṫ = κ T_,xx,  κ = k/(ρc) = 1,  x ∈ [0, L], L = 0.1,  T(x, 0) = 0,
//           Fig. 5a: T(0, t) = T(L, t) = 1                      (Case::both_hot)
//   Eq. 17  Fig. 5b: T(0, t) = 1, T_,x(L, t) = 0 (insulated)    (Case::insulated)
//   T_,xx from Eq. 12 (with Eq. 10's T_,x inside it), the symmetric weight |∂w/∂x| or w.
//
// Everything that belongs to this scene lives here: its parameters (Config), its exact solution
// (the Fourier series of PAPER.md, with an image series for the first instants), the assembled
// semi-discrete system (System: Eq. 12 built once) and run(), which marches Eq. 16 to each
// output time exactly and returns the profiles. Nothing here writes a file.
//
// Boundaries (Boundary):
//   paper — the end particle carries the prescribed temperature; Eq. 12 uses the one-sided sums
//           near the ends; at the insulated end the prescribed slope enters Eq. 12 as (∂T/∂x)_I
//           (sph::End::slope, Eq. 17).
//   ghost — mirror particles: T odd about 1 at a hot end (consistent: T_,t = 0 there, so
//           T_,xx = 0), even at the insulated end (T_,x = 0 and T_,xxx = T_,tx/κ = 0).
// The default, ghost, gives on the unknowns an operator H⁻¹·(symmetric), H the cells (½ at the
// insulated end), with non-negative off-diagonal entries and row sums ≤ 0 (checked for
// h/Δx = 1, 1.5, 2 and both weights in tests/test_dynamics.cpp): its eigenvalues are real and
// ≤ 0 (similar to a symmetric matrix; Gershgorin), and forward Euler is stable exactly for
// Δt ≤ 2/ρ(κ D2). The paper's one-sided rows are not symmetrisable; at h/Δx ≥ 1.5 with
// |∂w/∂x| a few eigenvalues are complex (found with numpy; real parts still < 0).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sph.hpp"

namespace rod {

using sph::Vec;

enum class Case {
  both_hot,  // Fig. 5a: T = 1 at both ends (Eq. 16)
  insulated  // Fig. 5b: T(0) = 1, T_,x(L) = 0 (Eq. 17)
};

// How the ends are closed (see the banner).
enum class Boundary {
  paper,  // end particle carries the value; one-sided Eq. 12 sums; slope datum as (∂T/∂x)_I
  ghost   // mirror particles: odd about the hot temperature, even at the insulated end (default)
};

// How T_,xx is computed.
enum class Method {
  cspm,     // Eq. 12 built once as a sparse sph::Operator, then only apply() per step (default)
  literal,  // Eq. 12 (and Eq. 10 inside it) summed over ALL J, kernel re-evaluated: O(N²)
  fd        // the textbook 3-point Laplacian (T_{I−1} − 2T_I + T_{I+1})/Δx²; insulated end:
            // the mirror value (ghost) or the one-sided 2nd-order T_N = (4T_{N−1} − T_{N−2})/3 (paper)
};

struct Config {
  // The scene, Eq. 16–17 (SI units).
  double kappa = 1;    // diffusivity k/(ρc) [m²/s]
  double L = 0.1;      // length of the rod [m]
  double T_hot = 1;    // temperature prescribed at the hot end(s) [K above the initial 0]
  Case ends = Case::both_hot;
  // The discretisation.
  std::size_t n = 51;        // particles on [0, L], both ends included
  double h_ratio = 1.5;      // smoothing length h/Δx
  double dt_factor = 0.5;    // Δt as a fraction of the largest stable forward-Euler step 2/ρ(κ D2)
  Vec times = {1e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2};  // output times [s] (L²/κ = 0.01 s)
  sph::Integrator integrator = sph::Integrator::euler;   // symplectic = euler for one field
  Boundary boundary = Boundary::ghost;
  sph::Weight weight = sph::Weight::absgrad;             // Eq. 12's symmetric weight
  Method method = Method::cspm;
  double blowup = 10;        // stop when |T| > blowup·T_hot or T is not finite
};

inline double spacing(const Config& cfg) { return cfg.L / double(cfg.n - 1); }  // Δx

// ---------------------------------------------------------------------------------------
// Exact solution. Both hot, on a rod of length ℓ (PAPER.md):
//   T/T_hot = 1 − Σ_{n odd} 4/(nπ) sin(nπx/ℓ) e^{−(nπ/ℓ)² κt}.
// The insulated rod of length L is half of a rod of length 2L hot at both ends (its middle is
// insulated by symmetry): the same series with ℓ = 2L, which is PAPER.md's second series.
// Terms: with a = (π/ℓ)² κt the tail after the odd term M is below
//   Σ_{n>M} (4/(nπ)) e^{−a n²} ≤ (4/(πM)) ∫_M^∞ e^{−a s²} ds ≤ 2 e^{−aM²}/(π a M²),
// and M is the first odd number that puts this under 1e-13. As t → 0 that M grows like
// √(30/a); when it would pass 100 terms the complementary-error-function image series is used
// instead (it converges fastest exactly there):
//   T/T_hot = Σ_{n≥0} (−1)^n [erfc((nℓ + x)/(2√κt)) + erfc(((n+1)ℓ − x)/(2√κt))],
// summed until both arguments pass 6.5 (erfc(6.5) < 4e-20).
inline int fourier_terms(double a) {  // the odd M of the tail bound above; grows as a → 0
  int M = 1;
  while (2 * std::exp(-a * M * M) / (3.14159265358979323846 * a * M * M) > 1e-13 && M < 1000001) M += 2;
  return M;
}
inline double hot_ends_fourier(double x, double t, double ell, double kappa) {
  const double pi = 3.14159265358979323846, a = pi * pi / (ell * ell) * kappa * t;
  double sum = 0;
  for (int n = 1, M = fourier_terms(a); n <= M; n += 2) sum += 4 / (n * pi) * std::sin(n * pi * x / ell) * std::exp(-a * n * n);
  return 1 - sum;
}
inline double hot_ends_images(double x, double t, double ell, double kappa) {
  const double s = 2 * std::sqrt(kappa * t);
  double sum = 0;
  for (int n = 0; (n * ell + x) / s < 6.5 || ((n + 1) * ell - x) / s < 6.5; ++n)
    sum += (n % 2 ? -1 : 1) * (std::erfc((n * ell + x) / s) + std::erfc(((n + 1) * ell - x) / s));
  return sum;
}
// T/T_hot on a rod of length ℓ hot at both ends, by whichever series is cheaper at t.
inline double hot_ends(double x, double t, double ell, double kappa) {
  if (t <= 0) return (x <= 0 || x >= ell) ? 1 : 0;  // the initial state, ends already hot
  const double pi = 3.14159265358979323846;
  if (fourier_terms(pi * pi / (ell * ell) * kappa * t) <= 199) return hot_ends_fourier(x, t, ell, kappa);  // ≤ 100 terms
  return hot_ends_images(x, t, ell, kappa);
}
inline double T_exact(const Config& cfg, double x, double t) {
  const double ell = cfg.ends == Case::both_hot ? cfg.L : 2 * cfg.L;
  return cfg.T_hot * hot_ends(x, t, ell, cfg.kappa);
}

// ---------------------------------------------------------------------------------------
// The assembled semi-discrete system of Eq. 16 on n particles, built once.
class System {
 public:
  Config cfg;
  double dx, h;
  Vec x;  // particle positions [m]

  explicit System(const Config& cfg_)
      : cfg(cfg_), dx(spacing(cfg_)), h(cfg_.h_ratio * spacing(cfg_)), x(sph::uniform_layout(0, cfg_.L, cfg_.n)) {
    const bool insulated = cfg.ends == Case::insulated;
    Vec x_all = x;  // the particles the sums run over: the real ones, plus mirrors (ghost)
    if (cfg.boundary == Boundary::ghost) {
      kL = sph::ghosts_needed(x, h, true), kR = sph::ghosts_needed(x, h, false);
      x_all = sph::mirrored(x, kL, kR);
    }
    const sph::Particles P(x_all, h);
    if (cfg.method == Method::literal) xa = P.x, dxa = P.dx, ua.resize(xa.size());
    if (cfg.method == Method::fd) return;
    if (cfg.boundary == Boundary::ghost) {  // T odd about T_hot at x = 0; odd or even at x = L
      D2 = sph::fold_ghosts(sph::cspm_dxx(P, cfg.weight), kL, kR, sph::Reflect::odd,
                            insulated ? sph::Reflect::even : sph::Reflect::odd);
    } else {  // Eq. 17: the insulated end's slope 0 enters Eq. 12 as (∂T/∂x)_N (datum gR)
      D2 = sph::cspm_dxx(P, cfg.weight, sph::End::free, insulated ? sph::End::slope : sph::End::free);
    }
    K = D2;  // κ·D2, once: the whole per-step work of method cspm is one apply()
    for (double& c : K.c) c *= cfg.kappa;
    for (double& b : K.bL) b *= cfg.kappa;
    for (double& b : K.bR) b *= cfg.kappa;
    K = sph::compress(K);  // the identical interior rows of the uniform layout, kept once
  }
  System(const System&) = delete;  // field() refers to *this
  System& operator=(const System&) = delete;

  // Ṫ = κ T_,xx (Eq. 16) at every particle; zero on the particles whose value is prescribed.
  void rate(const Vec& T, Vec& T_dot) const {
    const std::size_t N = T.size();
    const bool insulated = cfg.ends == Case::insulated;
    // the datum at x = L: the hot temperature (ghost: odd reflection) or the slope 0
    const double gR = insulated ? 0 : cfg.T_hot;
    if (cfg.method == Method::cspm) {
      sph::apply(K, T, T_dot, cfg.T_hot, gR);
    } else {
      if (cfg.method == Method::fd) fd_dxx(T, T_dot);
      else literal_dxx(T, T_dot);
      for (double& r : T_dot) r *= cfg.kappa;
    }
    T_dot[0] = 0;
    if (!insulated || (cfg.method == Method::fd && cfg.boundary == Boundary::paper)) T_dot[N - 1] = 0;
  }
  // The prescribed values: T_1 = T_hot, and T_N = T_hot (both hot) or, for fd with the paper's
  // one-sided ends, the value that makes the 2nd-order one-sided slope zero.
  void fix(Vec& T) const {
    const std::size_t N = T.size();
    T[0] = cfg.T_hot;
    if (cfg.ends == Case::both_hot) T[N - 1] = cfg.T_hot;
    else if (cfg.method == Method::fd && cfg.boundary == Boundary::paper) T[N - 1] = (4 * T[N - 2] - T[N - 3]) / 3;
  }
  sph::OneField field() const {
    sph::OneField F;
    F.F = [this](double, const Vec& T, Vec& T_dot) { rate(T, T_dot); };
    F.fix = [this](double, Vec& T) { fix(T); };
    return F;
  }

  sph::Operator D2;  // Eq. 12 with the ends folded in (method cspm)

 private:
  sph::Operator K;             // κ·D2
  std::size_t kL = 0, kR = 0;  // mirror particles beyond x = 0 and x = L (ghost)
  Vec xa, dxa;                 // all particles and cells (method literal)
  mutable Vec ua;              // their values, mirrors filled in (scratch)

  // Eq. 12 read literally, J over ALL particles, every kernel value computed afresh:
  //   T_,xx,I = [Σ_J (T_J − T_I) S_IJ Δx_J − (∂T/∂x)_I Σ_J (x_J − x_I) S_IJ Δx_J] / [½ Σ_J (x_J − x_I)² S_IJ Δx_J],
  // S = |∂w_IJ/∂x| or w_IJ, (∂T/∂x)_I from Eq. 10 (W = ∂w_IJ/∂x) or, at the paper's insulated
  // end, the prescribed slope 0 (Eq. 17).
  void literal_dxx(const Vec& T, Vec& out) const {
    const std::size_t N = T.size();
    const bool insulated = cfg.ends == Case::insulated;
    for (std::size_t m = 1; m <= kL; ++m) ua[kL - m] = 2 * cfg.T_hot - T[m];
    for (std::size_t I = 0; I < N; ++I) ua[kL + I] = T[I];
    for (std::size_t m = 1; m <= kR; ++m) ua[kL + N - 1 + m] = insulated ? T[N - 1 - m] : 2 * cfg.T_hot - T[N - 1 - m];
    out.resize(N);
    for (std::size_t I = 0; I < N; ++I) {
      const std::size_t i = kL + I;
      double num = 0, den = 0, A = 0, B = 0, C = 0;
      for (std::size_t J = 0; J < xa.size(); ++J) {
        const double r = xa[J] - xa[i], dT = ua[J] - ua[i];
        const double W = sph::dw_dx(xa[i], xa[J], h);
        const double S = cfg.weight == sph::Weight::absgrad ? std::abs(W) : sph::w(std::abs(r) / h, h);
        num += dT * W * dxa[J], den += r * W * dxa[J];                         // Eq. 10
        A += dT * S * dxa[J], B += r * S * dxa[J], C += r * r * S * dxa[J];  // Eq. 12
      }
      const bool slope_given = insulated && cfg.boundary == Boundary::paper && I == N - 1;
      const double T_x = slope_given ? 0 : num / den;
      out[I] = (A - T_x * B) / (C / 2);
    }
  }

  // The speed baseline: the 3-point Laplacian, a bare fixed-stencil loop.
  void fd_dxx(const Vec& T, Vec& out) const {
    const std::size_t N = T.size();
    const double r = 1 / (dx * dx);
    out.resize(N);
    out[0] = 0;
    for (std::size_t I = 1; I + 1 < N; ++I) out[I] = (T[I - 1] - 2 * T[I] + T[I + 1]) * r;
    out[N - 1] = 2 * (T[N - 2] - T[N - 1]) * r;  // mirror T_{N+1} = T_{N−1} (used when insulated, ghost)
  }
};

// ---------------------------------------------------------------------------------------
// The linear right-hand side with zero boundary data (T_hot = 0): Ṫ = κ D2 T on the n
// particles, zero rows for the prescribed values. Its eigenvalues λ are the decay rates;
// forward Euler is stable for Δt·|λ| ≤ 2 when they are real and negative.
inline std::function<void(const Vec&, Vec&)> linear_rhs(Config cfg) {
  cfg.T_hot = 0;
  if (cfg.method == Method::literal) cfg.method = Method::cspm;  // the same numbers, cheaper
  auto S = std::make_shared<System>(cfg);
  auto T = std::make_shared<Vec>();
  return [S, T](const Vec& in, Vec& out) {
    *T = in;
    S->fix(*T);  // the prescribed values, now homogeneous
    S->rate(*T, out);
  };
}

// The largest stable forward-Euler step 2/ρ(κ D2) [s], ρ by sph::spectral_radius.
inline double dt_stable(const Config& cfg) { return 2 / sph::spectral_radius(linear_rhs(cfg), cfg.n); }

// The likely reason a run grew, in words a user can act on.
inline std::string blowup_cause(const Config& cfg) {
  if (cfg.integrator == sph::Integrator::leapfrog)
    return "leapfrog (Richardson's two-step scheme) is unstable for diffusion at any dt; use --integrator euler";
  if (cfg.dt_factor > 1)
    return "dt above the stability limit 2/rho(kappa*D2) of forward Euler; lower --dt-factor below 1";
  if (cfg.dt_factor > 0.99)
    return "dt at the stability limit: rho(kappa*D2) comes from power iteration, which is up to 0.3% low, so "
           "the limit is slightly over-estimated; lower --dt-factor to 0.99 or less";
  return "growth below the forward-Euler limit: eigenvalues of kappa*D2 that are not real and negative";
}

// ---------------------------------------------------------------------------------------
struct Profile {
  double t;          // output time [s], hit exactly
  Vec T, T_exact;    // at every particle
  double max_error;  // max_I |T_I − T_exact(x_I, t)|
};
struct Result {
  Vec x;                        // particle positions [m]
  double dt = 0;                // the time step used (the last step before each output time is shorter) [s]
  double dt_stable = 0;         // 2/ρ(κ D2) [s]
  std::size_t steps = 0;        // steps taken
  std::vector<Profile> profiles;  // one per output time reached, in increasing time
  bool blew_up = false;         // the run stopped at the first sign of growth
  std::size_t blowup_step = 0;  // the step after which |T| > blowup·T_hot or T is not finite
  double blowup_time = 0;       // its time [s]
};

// Marches Eq. 16 from T = 0 (ends already at their prescribed values) through cfg.times
// (sorted), shortening the last step before each output time to land on it exactly. A
// shortened step restarts leapfrog's two-step scheme with an Euler step.
inline Result run(const Config& cfg) {
  // 1. The system, built once; the step from the operator's spectral radius.
  const System S(cfg);
  const sph::OneField F = S.field();
  Result R;
  R.x = S.x;
  R.dt_stable = dt_stable(cfg);
  R.dt = cfg.dt_factor * R.dt_stable;
  Vec T(cfg.n, 0), T_prev;
  S.fix(T);
  Vec times = cfg.times;
  std::sort(times.begin(), times.end());

  // 2. March to each output time in turn.
  double t = 0;
  const double limit = cfg.blowup * std::abs(cfg.T_hot);
  for (double t_out : times) {
    while (t < t_out) {
      double dt = R.dt;
      const bool last = t_out - t <= dt * (1 + 1e-9);
      if (last) {
        dt = t_out - t;
        if (dt != R.dt) T_prev.clear();  // leapfrog needs equal steps: restart it
      }
      sph::step(cfg.integrator, F, t, dt, T, T_prev);
      t = last ? t_out : t + dt;
      ++R.steps;
      bool grown = false;
      for (double v : T) grown |= !(std::abs(v) <= limit);  // NaN counts as grown
      if (grown) {
        R.blew_up = true, R.blowup_step = R.steps, R.blowup_time = t;
        return R;
      }
    }
    // 3. The profile and its distance from the exact solution.
    Profile P{t, T, Vec(cfg.n), 0};  // t == t_out: the last step landed on it
    for (std::size_t I = 0; I < cfg.n; ++I) {
      P.T_exact[I] = T_exact(cfg, S.x[I], t);
      P.max_error = std::max(P.max_error, std::abs(T[I] - P.T_exact[I]));
    }
    R.profiles.push_back(std::move(P));
  }
  return R;
}

}  // namespace rod
