// rod.hpp — heat conduction in a rod, Sec. 5.2 and Fig. 5 of the paper.
//
//   Eq. 16  Ṫ = κ T_,xx,  κ = k/(ρc) = 1,  x ∈ [0, L], L = 0.1,  T(x, 0) = 0,
//           Fig. 5a: T(0, t) = T(L, t) = 1                      (Case::both_hot)
//   Eq. 17  Fig. 5b: T(0, t) = 1, T_,x(L, t) = 0 (insulated)    (Case::insulated)
//   T_,xx from Eq. 12 (with Eq. 10's T_,x inside it), the symmetric weight |∂w/∂x| or w.
//
// Everything that belongs to this scene lives here: its parameters (Config), its exact solution
// (the Fourier series of docs/paper.md, with an image series for the first instants), the assembled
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
// insulated end): similar to a symmetric matrix, so its eigenvalues are real. Up to h/Δx ≈ 3
// its off-diagonal entries are also non-negative with row sums ≤ 0, so by Gershgorin they are
// ≤ 0 (tests/test_rod.cpp checks this at h/Δx = 1.4); from h/Δx = 3.05 (cubic spline), 2.55
// (quintic), 2.90 (Wendland C2) some entries are negative (n = 101, steps of 0.05) and that
// argument no longer applies, though the spectrum measured stays real and ≤ 0. Forward Euler is
// then stable exactly for Δt ≤ 2/ρ(κ D2). The paper's one-sided rows are not symmetrisable; at h/Δx ≥ 1.5 with
// |∂w/∂x| a few eigenvalues are complex (found with numpy; real parts still < 0).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "examples/operators/layout.hpp"
#include "examples/operators/spectral.hpp"
#include "examples/support/band_width.hpp"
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

struct Config {
  // The scene, Eq. 16–17 (SI units).
  double kappa = 1;    // diffusivity k/(ρc) [m²/s]
  double L = 0.1;      // length of the rod [m]
  double T_hot = 1;    // temperature prescribed at the hot end(s) [K above the initial 0]
  Case ends = Case::both_hot;
  // The discretisation.
  std::size_t n = 51;        // particles on [0, L], both ends included
  methods::Layout layout;    // where they sit (uniform)
  double h_ratio = 1.5;      // smoothing length h/Δx, Δx the mean spacing
  sph::Kernel kernel = sph::cubic;  // Eq. 4
  std::string method = "cspm";      // T_,xx: Eq. 12 (cspm), three-point differences (fd), sbp or sbp2 twice
  double dt_factor = 0.5;    // Δt as a fraction of the largest stable forward-Euler step 2/ρ(κ D2)
  Vec times = {1e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2};  // output times [s] (L²/κ = 0.01 s)
  sph::Integrator integrator = sph::Integrator::euler;   // symplectic = euler for one field
  Boundary boundary = Boundary::ghost;
  sph::Weight weight = sph::Weight::absgrad;             // Eq. 12's symmetric weight
  double blowup = 10;        // stop when |T| > blowup·T_hot or T is not finite
};

inline double spacing(const Config& cfg) { return cfg.L / double(cfg.n - 1); }  // Δx

// ---------------------------------------------------------------------------------------
// Exact solution. Both hot, on a rod of length ℓ (docs/paper.md):
//   T/T_hot = 1 − Σ_{n odd} 4/(nπ) sin(nπx/ℓ) e^{−(nπ/ℓ)² κt}.
// The insulated rod of length L is half of a rod of length 2L hot at both ends (its middle is
// insulated by symmetry): the same series with ℓ = 2L, which is the paper's second series.
// Terms: with a = (π/ℓ)² κt the tail after the odd term M is below
//   Σ_{n>M} (4/(nπ)) e^{−a n²} ≤ (4/(πM)) ∫_M^∞ e^{−a s²} ds ≤ 2 e^{−aM²}/(π a M²),
// and M is the first odd number that puts this under 1e-13. As t → 0 that M grows like
// √(30/a); when it would pass 100 terms the complementary-error-function image series is used
// instead (it converges fastest exactly there):
//   T/T_hot = Σ_{n≥0} (−1)^n [erfc((nℓ + x)/(2√κt)) + erfc(((n+1)ℓ − x)/(2√κt))],
// summed until both arguments pass 6.5 (erfc(6.5) < 4e-20).
inline double fourier_tail(double a, int M) {  // the tail bound above, after the odd term M (falls as M grows)
  return 2 * std::exp(-a * M * M) / (3.14159265358979323846 * a * M * M);
}
inline int fourier_terms(double a) {  // the odd M of the tail bound above; grows as a → 0
  int M = 1;
  while (fourier_tail(a, M) > 1e-13 && M < 1000001) M += 2;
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
  // ≤ 100 terms (fourier_terms ≤ 199), decided by the bound at 199 itself: at a tiny t the count
  // would run to hundreds of thousands of terms for every particle only to be discarded
  if (fourier_tail(pi * pi / (ell * ell) * kappa * t, 199) <= 1e-13) return hot_ends_fourier(x, t, ell, kappa);
  return hot_ends_images(x, t, ell, kappa);
}
inline double T_exact(const Config& cfg, double x, double t) {
  const double ell = cfg.ends == Case::both_hot ? cfg.L : 2 * cfg.L;
  return cfg.T_hot * hot_ends(x, t, ell, cfg.kappa);
}

// ---------------------------------------------------------------------------------------
// T_,xx on the scene's particles with its ends closed: Eq. 12 (cspm) here; three-point
// differences (fd) and the summation-by-parts first derivative twice (sbp, sbp2, which close their
// own ends) in rod_methods.cpp.
sph::Operator second_derivative_beyond(const Config& cfg, const Vec& x);
inline bool own_ends(const Config& cfg) { return cfg.method == "sbp" || cfg.method == "sbp2"; }
const std::vector<std::string>& method_names();  // cspm, fd, sbp, sbp2
double sbp2_h_ratio(const sph::Kernel& K);        // sbp2's own h/Δx (the bar's: bar.hpp)
inline sph::Operator second_derivative(const Config& cfg, const Vec& x) {
  if (cfg.method != "cspm") return second_derivative_beyond(cfg, x);
  const bool insulated = cfg.ends == Case::insulated;
  const double h = cfg.h_ratio * spacing(cfg);
  const sph::Weight S = cfg.weight;
  // Mirrors: T odd about T_hot at x = 0; odd at a hot x = L, even at an insulated one.
  if (cfg.boundary == Boundary::ghost)
    return sph::assemble([S](const sph::Particles& P) { return sph::cspm_dxx(P, S); }, x, h, cfg.kernel,
                         sph::Reflect::odd, insulated ? sph::Reflect::even : sph::Reflect::odd);
  // The paper's ends: one-sided rows; the insulated end's slope 0 enters Eq. 12 as (∂T/∂x)_N
  // (Eq. 17, datum gR).
  return sph::cspm_dxx(sph::Particles(x, h, cfg.kernel), cfg.weight, sph::End::free,
                       insulated ? sph::End::slope : sph::End::free);
}

// What building the System below costs, said before it is built (fig5_heat's estimate; the
// march's own is counted once the system gives its time step). W the neighbours of a row. Eq. 12
// and fd: their kernel sums, about 0.3 + 0.05 W µs a particle, and the operator, 8 B a coefficient
// (folded from its mirrors in place) and 32 B a row (the positions, the row's start); sbp and
// sbp2: their construction (methods::sbp_build_cost), then D·Z·D, about 2W wide, W² products a
// row at about 5 ns. Measured: tests/test_estimates.cpp.
ex::BuildCost build_cost(const Config& cfg);  // (rod_methods.cpp: sbp's construction is counted there)

// The assembled semi-discrete system of Eq. 16 on n particles, built once.
class System {
 public:
  Config cfg;
  Vec x;            // particle positions [m]
  sph::Operator K;  // κ·T_,xx: the whole per-step work

  explicit System(const Config& cfg_) : cfg(cfg_), x(cfg_.layout.on(0, cfg_.L, cfg_.n)) {
    K = second_derivative(cfg, x);
    K.scale(cfg.kappa);
  }
  System(const System&) = delete;  // field() refers to *this
  System& operator=(const System&) = delete;

  // Ṫ = κ T_,xx (Eq. 16) at every particle; zero on the particles whose value is prescribed.
  void rate(const Vec& T, Vec& T_dot) const {
    const bool insulated = cfg.ends == Case::insulated;
    K.apply(T, T_dot, cfg.T_hot, insulated ? 0 : cfg.T_hot);  // data: T_hot, and T_hot or the slope 0
    T_dot[0] = 0;
    if (!insulated) T_dot.back() = 0;
  }
  void fix(Vec& T) const {  // the prescribed values
    T[0] = cfg.T_hot;
    if (cfg.ends == Case::both_hot) T.back() = cfg.T_hot;
  }
  sph::OneField field() const {
    sph::OneField F;
    F.F = [this](double, const Vec& T, Vec& T_dot) { rate(T, T_dot); };
    F.fix = [this](double, Vec& T) { fix(T); };
    return F;
  }
};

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
// (sorted, duplicates once), shortening the last step before each output time to land on it
// exactly; a shortened step restarts leapfrog's two-step scheme with an Euler step. dt is
// cfg.dt_factor times dt_stable, passed in (the caller computes it once). on_level(steps), when
// given, is called after every step (a progress display).
inline Result run(const System& S, double dt_stable_, const std::function<void(std::size_t)>& on_level = {}) {
  const Config& cfg = S.cfg;
  const sph::OneField F = S.field();
  Result R;
  R.x = S.x;
  R.dt_stable = dt_stable_;
  R.dt = cfg.dt_factor * R.dt_stable;
  Vec T(cfg.n, 0), T_prev;
  S.fix(T);
  Vec times = cfg.times;
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());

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
      if (on_level) on_level(R.steps);
      bool grown = false;
      for (double v : T) grown |= !(std::abs(v) <= limit);  // NaN counts as grown
      if (grown) {
        R.blew_up = true;
        R.blowup_step = R.steps;
        R.blowup_time = t;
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

// ---------------------------------------------------------------------------------------
// The stable time step (docs/stability.md).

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
