// bar.hpp — the stress wave in an elastic bar, Sec. 5.1 and Fig. 4 of the paper.
//
//   Eq. 13  v̇ = σ_,x / ρ,   σ̇ = E v_,x        (v and σ both carried on the particles)
//   Eq. 14  c = √(E/ρ); E = 227 GPa, ρ = 7800 kg/m³, L = 0.1 m; at rest at t = 0;
//           σ(0, t) = p(t) = −1 GPa for 0 ≤ t < 5.561 µs (compression is negative), Δt = 0.3 Δx/c
//   Eq. 15  fixed at x = L: v(L, t) = 0; free at x = 0 once the pulse is over: σ(0, t) = 0.
//
// Everything that belongs to this scene lives here: its parameters (Config), its exact
// solutions (the method of images and the modal sum), the assembled semi-discrete system
// (System: Eq. 10 for σ_,x and v_,x, built once) and run(), which marches Eq. 13 and returns
// the history at the probe. Nothing here writes a file: the programs do the I/O.
//
// Boundaries (Boundary):
//   paper — the end particle carries the prescribed value (σ_1 = p(t), v_N = 0) and every
//           derivative uses the one-sided CSPM sums of Eq. 10 near the ends.
//   ghost — mirror particles beyond each end: σ odd about p(t) and v even at x = 0, v odd about
//           0 and σ even at x = L (the reflection principle of the wave equation: σ_,xx = p̈/c² = 0
//           at x = 0 and σ_,x = ρ v̇ = 0 at x = L, so the mirrored fields are smooth to all
//           orders). The end particles still carry the prescribed values.
// Why the default is ghost: with the paper's one-sided rows the semi-discrete operator
// [[0, D_σ/ρ], [E D_v, 0]] has eigenvalues with positive real part for every h/Δx > 1 (at
// N = 51, h/Δx = 1.2: max Re λ = 0.0168 c/Δx), a growth no time step can remove; with mirror
// particles the rows obey a summation-by-parts identity with the half-cell weights H,
// H_v D_σ = −(H_σ D_v)ᵀ, so the discrete energy ½ Σ H (ρ v² + σ²/E) is conserved and every
// eigenvalue is imaginary. tests/test_dynamics.cpp checks both statements.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sph.hpp"

namespace bar {

using sph::Vec;

// How the two ends are closed (see the banner).
enum class Boundary {
  paper,  // end particle carries the value; one-sided Eq. 10 sums (unstable for h/Δx > 1)
  ghost   // mirror particles: odd about a prescribed value, even for a zero slope (default)
};

// How σ_,x and v_,x are computed.
enum class Method {
  cspm,     // Eq. 10 built once as a sparse sph::Operator, then only apply() per step (default)
  literal,  // Eq. 10 summed over ALL J with the kernel re-evaluated at every call: O(N²)
  fd        // textbook central differences (u_{I+1} − u_{I−1})/2Δx on the same particles;
            // ends: one-sided 2nd order (paper) or the same mirror values (ghost)
};

struct Config {
  // The scene, Eq. 14–15 (SI units).
  double E = 227e9;           // Young's modulus [Pa]
  double rho = 7800;          // density [kg/m³]
  double L = 0.1;             // length of the bar [m]
  double p0 = -1e9;           // stress applied at x = 0 during the pulse [Pa] (compression < 0)
  double t_pulse = 5.561e-6;  // pulse duration [s] (0.3 L/c)
  // The discretisation.
  std::size_t n = 501;        // particles on [0, L], both ends included (the paper's 501 nodes)
  double h_ratio = 1.2;       // smoothing length h/Δx
  double cfl = 0.3;           // c·Δt/Δx (the paper's Δt = 0.3 Δx/c)
  double t_end = 150e-6;      // end of the run [s] (≈ 8 transits L/c)
  sph::Integrator integrator = sph::Integrator::leapfrog;  // bounded and 2nd order
  Boundary boundary = Boundary::ghost;
  Method method = Method::cspm;
  // What to record.
  double probe = 0.05;        // where the stress history is taken [m] (mid-bar)
  int modes = 100;            // fixed–free modes in the modal reference (0: skip it)
  Vec snapshots;              // times [s] at which the whole bar is kept (nearest step)
  double blowup = 10;         // stop when |σ| > blowup·|p0| or σ is not finite
};

inline double wave_speed(const Config& cfg) { return std::sqrt(cfg.E / cfg.rho); }  // Eq. 14
inline double spacing(const Config& cfg) { return cfg.L / double(cfg.n - 1); }        // Δx
inline double time_step(const Config& cfg) { return cfg.cfl * spacing(cfg) / wave_speed(cfg); }

// The applied stress history p(t) of Eq. 14: p0 on [0, t_pulse), zero before and after.
inline double p(const Config& cfg, double t) { return (t >= 0 && t < cfg.t_pulse) ? cfg.p0 : 0.0; }

// ---------------------------------------------------------------------------------------
// Exact solution by the method of images (d'Alembert): the incident wave p(t − x/c), its
// reflection at the fixed end with the same sign (the stress doubles where they overlap),
// at the free end with the opposite sign (compression returns as tension), and so on:
//   σ(x, t) = Σ_{n≥0} (−1)^n [p(t − (2nL + x)/c) + p(t − (2(n+1)L − x)/c)].
// A right-going wave carries v = −σ/(ρc), a left-going one v = +σ/(ρc):
//   v(x, t) = (1/ρc) Σ_{n≥0} (−1)^n [−p(t − (2nL + x)/c) + p(t − (2(n+1)L − x)/c)].
inline double sigma_images(const Config& cfg, double x, double t) {
  const double c = wave_speed(cfg), L = cfg.L;
  double sum = 0;
  for (int n = 0; (2 * n * L + x) / c <= t; ++n) {  // later images have not arrived yet
    const double sign = n % 2 ? -1 : 1;
    sum += sign * (p(cfg, t - (2 * n * L + x) / c) + p(cfg, t - (2 * (n + 1) * L - x) / c));
  }
  return sum;
}
inline double v_images(const Config& cfg, double x, double t) {
  const double c = wave_speed(cfg), L = cfg.L;
  double sum = 0;
  for (int n = 0; (2 * n * L + x) / c <= t; ++n) {
    const double sign = n % 2 ? -1 : 1;
    sum += sign * (-p(cfg, t - (2 * n * L + x) / c) + p(cfg, t - (2 * (n + 1) * L - x) / c));
  }
  return sum / (cfg.rho * c);
}

// ---------------------------------------------------------------------------------------
// Modal superposition (the paper's SAP2000 check, undamped), in closed form.
// Fixed–free modes φ_n = cos(k_n x), k_n = (2n − 1)π/(2L): φ_n'(0) = 0, φ_n(L) = 0, ∫φ_n² = L/2.
// With u = Σ q_n(t) φ_n(x), Eq. 13 tested with φ_n (by parts; σ(0) = p(t), φ_n(L) = 0) gives
//   ρ (L/2) q̈_n = −E k_n² (L/2) q_n − p(t)   →   q̈_n + ω_n² q_n = −2 p(t)/(ρL),  ω_n = c k_n.
// From rest, Duhamel's integral for p = p0 on [0, t_pulse) is closed form (t1 = min(t, t_pulse)):
//   q_n(t) = −(2 p0/(ρ L ω_n²)) [cos ω_n(t − t1) − cos ω_n t],
// and σ = E u_,x = −E Σ k_n q_n sin(k_n x), with E/(ρ ω_n²) = 1/k_n²:
//   σ(x, t) = Σ_n (2 p0/(L k_n)) sin(k_n x) [cos ω_n(t − t1) − cos ω_n t].
// As the number of modes grows this tends to the method of images: Σ_n (2/(L k_n)) sin(k_n x)
// is the quarter-wave sine series of 1 on (0, L), and cos(c k_n τ) sin(k_n x) splits it into
// the two shifts x ± cτ of that series' extension (odd about 0, even about L): the images.
// The convergence is slow (terms ~ 1/n) and rings near the fronts (Gibbs).
struct Modal {
  Vec a, omega;  // a_n = (2 p0/(L k_n)) sin(k_n x), ω_n = c k_n
  double t_pulse;
  Modal(const Config& cfg, double x, int modes) : t_pulse(cfg.t_pulse) {
    const double pi = 3.14159265358979323846;
    for (int n = 1; n <= modes; ++n) {
      const double k = (2 * n - 1) * pi / (2 * cfg.L);
      a.push_back(2 * cfg.p0 / (cfg.L * k) * std::sin(k * x));
      omega.push_back(wave_speed(cfg) * k);
    }
  }
  double operator()(double t) const {
    if (t <= 0) return 0;
    const double t1 = std::min(t, t_pulse);
    double sigma = 0;
    for (std::size_t n = 0; n < a.size(); ++n)
      sigma += a[n] * (std::cos(omega[n] * (t - t1)) - std::cos(omega[n] * t));
    return sigma;
  }
};
inline double sigma_modal(const Config& cfg, double x, double t, int modes) { return Modal(cfg, x, modes)(t); }

// ---------------------------------------------------------------------------------------
// The assembled semi-discrete system of Eq. 13 on n particles. Built once per scene: the
// neighbours and weights of Eq. 10 never change (the particles do not move).
class System {
 public:
  Config cfg;
  double c, dx, h, dt;
  Vec x;  // particle positions [m]

  explicit System(const Config& cfg_)
      : cfg(cfg_), c(wave_speed(cfg_)), dx(spacing(cfg_)), h(cfg_.h_ratio * spacing(cfg_)), dt(time_step(cfg_)),
        x(sph::uniform_layout(0, cfg_.L, cfg_.n)) {
    Vec x_all = x;  // the particles the sums run over: the real ones, plus mirrors (ghost)
    if (cfg.boundary == Boundary::ghost) {
      kL = sph::ghosts_needed(x, h, true), kR = sph::ghosts_needed(x, h, false);
      x_all = sph::mirrored(x, kL, kR);
    }
    const sph::Particles P(x_all, h);
    if (cfg.method == Method::literal) xa = P.x, dxa = P.dx, ua.resize(xa.size());
    // Eq. 10 for both fields (cspm; literal uses it only for linear_rhs, fd not at all).
    const sph::Operator D = sph::cspm_dx(P);
    if (cfg.boundary == Boundary::ghost) {
      D_sigma = sph::fold_ghosts(D, kL, kR, sph::Reflect::odd, sph::Reflect::even);  // σ: odd about p(t) | even
      D_v = sph::fold_ghosts(D, kL, kR, sph::Reflect::even, sph::Reflect::odd);      // v: even | odd about 0
    } else {
      D_sigma = D_v = D;  // one-sided sums at the ends
    }
    // Eq. 13's factors, once; compress() keeps the identical interior rows of this uniform
    // layout as one stencil, so a step streams little more than the fields themselves.
    A_v = sph::compress(scaled(D_sigma, 1 / cfg.rho)), A_sigma = sph::compress(scaled(D_v, cfg.E));
  }
  System(const System&) = delete;  // fields() refers to *this
  System& operator=(const System&) = delete;

  // Eq. 13: v̇ = σ_,x / ρ at every particle, σ(0) = p(t) entering the mirrors.
  void v_dot(double t, const Vec& sigma, Vec& out) const {
    if (cfg.method == Method::cspm) return sph::apply(A_v, sigma, out, p(cfg, t), 0);
    if (cfg.method == Method::fd) fd_dx(sigma, out, Fold::odd_even, p(cfg, t));
    else literal_dx(sigma, out, sph::Reflect::odd, sph::Reflect::even, p(cfg, t));
    for (double& r : out) r /= cfg.rho;
  }
  // Eq. 13: σ̇ = E v_,x at every particle, v(L) = 0 entering the mirrors.
  void sigma_dot(const Vec& v, Vec& out) const {
    if (cfg.method == Method::cspm) return sph::apply(A_sigma, v, out, 0, 0);
    if (cfg.method == Method::fd) fd_dx(v, out, Fold::even_odd, 0);
    else literal_dx(v, out, sph::Reflect::even, sph::Reflect::odd, 0);
    for (double& r : out) r *= cfg.E;
  }
  // Eq. 13 in the form sph::step takes: p = v, q = σ; the end particles carry the data.
  sph::TwoFields fields() const {
    sph::TwoFields S;
    S.P = [this](double t, const Vec& sigma, Vec& v_dot_) { v_dot(t, sigma, v_dot_); };
    S.Q = [this](double, const Vec& v, Vec& sigma_dot_) { sigma_dot(v, sigma_dot_); };
    S.fix_p = [](double, Vec& v) { v.back() = 0; };                     // Eq. 15: fixed at x = L
    S.fix_q = [this](double t, Vec& sigma) { sigma[0] = p(cfg, t); };  // Eq. 14: σ(0, t) = p(t)
    return S;
  }

  sph::Operator D_sigma, D_v;  // Eq. 10 for σ_,x and v_,x, the boundary folded in

 private:
  sph::Operator A_v, A_sigma;  // D_σ/ρ and E·D_v: the whole per-step work of method cspm
  std::size_t kL = 0, kR = 0;  // mirror particles beyond x = 0 and x = L (ghost)

  static sph::Operator scaled(sph::Operator D, double s) {
    for (double& c_ : D.c) c_ *= s;
    for (double& b : D.bL) b *= s;
    for (double& b : D.bR) b *= s;
    return D;
  }
  Vec xa, dxa;                 // all particles and cells (method literal)
  mutable Vec ua;              // their values, mirrors filled in (scratch, no allocation per step)

  // Eq. 10 read literally: (∂u/∂x)_I = Σ_J (u_J − u_I) W_IJ Δx_J / Σ_J (x_J − x_I) W_IJ Δx_J,
  // W_IJ = ∂w_IJ/∂x evaluated afresh for every pair (zero beyond 2h), J over ALL particles.
  void literal_dx(const Vec& u, Vec& out, sph::Reflect left, sph::Reflect right, double gL) const {
    const std::size_t N = u.size();
    for (std::size_t m = 1; m <= kL; ++m) ua[kL - m] = left == sph::Reflect::odd ? 2 * gL - u[m] : u[m];
    for (std::size_t I = 0; I < N; ++I) ua[kL + I] = u[I];
    for (std::size_t m = 1; m <= kR; ++m)  // v is odd about 0, σ even at x = L
      ua[kL + N - 1 + m] = right == sph::Reflect::odd ? -u[N - 1 - m] : u[N - 1 - m];
    out.resize(N);
    for (std::size_t I = 0; I < N; ++I) {
      const std::size_t i = kL + I;
      double num = 0, den = 0;
      for (std::size_t J = 0; J < xa.size(); ++J) {
        const double W_dx = sph::dw_dx(xa[i], xa[J], h) * dxa[J];
        num += (ua[J] - ua[i]) * W_dx;
        den += (xa[J] - xa[i]) * W_dx;
      }
      out[I] = num / den;
    }
  }

  // The speed baseline: a bare fixed-stencil loop, u_,x ≈ (u_{I+1} − u_{I−1})/2Δx inside.
  // Ends: paper — one-sided 2nd order (−3u_1 + 4u_2 − u_3)/2Δx and its mirror image;
  //       ghost — the mirror values (odd: u_ghost = 2g − u_mirror, even: u_ghost = u_mirror).
  enum class Fold { odd_even, even_odd };  // σ: odd at 0, even at L;  v: even at 0, odd at L
  void fd_dx(const Vec& u, Vec& out, Fold fold, double gL) const {
    const std::size_t N = u.size();
    const double r = 1 / (2 * dx);
    out.resize(N);
    for (std::size_t I = 1; I + 1 < N; ++I) out[I] = (u[I + 1] - u[I - 1]) * r;
    if (cfg.boundary == Boundary::paper) {
      out[0] = (-3 * u[0] + 4 * u[1] - u[2]) * r;
      out[N - 1] = (3 * u[N - 1] - 4 * u[N - 2] + u[N - 3]) * r;
    } else if (fold == Fold::odd_even) {
      out[0] = (u[1] - (2 * gL - u[1])) * r;  // ghost 2g − u_2
      out[N - 1] = 0;                         // ghost u_{N−1}: (u_{N−1} − u_{N−1})/2Δx
    } else {
      out[0] = 0;
      out[N - 1] = (-u[N - 2] - u[N - 2]) * r;  // ghost −u_{N−1} (odd about 0)
    }
  }
};

// ---------------------------------------------------------------------------------------
// The linear right-hand side of the assembled system with zero boundary data, on the state
// (v_1..v_N, σ_1..σ_N) (2n unknowns): A(v, σ) = (D_σ σ/ρ, E D_v v), rows of the prescribed
// values (σ_1, v_N) set to zero. Its eigenvalues are ±iω for a bounded scheme; sph::spectral_radius
// of it is ω_max, and symplectic Euler and leapfrog are stable while Δt·ω_max ≤ 2.
// (method literal gives the same numbers as cspm, so its cheaper operator stands in.)
inline std::function<void(const Vec&, Vec&)> linear_rhs(Config cfg) {
  cfg.p0 = 0;  // homogeneous boundary data
  if (cfg.method == Method::literal) cfg.method = Method::cspm;
  auto S = std::make_shared<System>(cfg);
  auto v = std::make_shared<Vec>(cfg.n), sigma = std::make_shared<Vec>(cfg.n), d = std::make_shared<Vec>();
  return [S, v, sigma, d](const Vec& in, Vec& out) {
    const std::size_t N = v->size();
    std::copy(in.begin(), in.begin() + long(N), v->begin());
    std::copy(in.begin() + long(N), in.end(), sigma->begin());
    v->back() = 0, (*sigma)[0] = 0;  // prescribed values carry no unknown
    out.assign(2 * N, 0);
    S->v_dot(0, *sigma, *d);
    std::copy(d->begin(), d->end() - 1, out.begin());  // v̇ at v_1..v_{N−1}
    S->sigma_dot(*v, *d);
    std::copy(d->begin() + 1, d->end(), out.begin() + long(N) + 1);  // σ̇ at σ_2..σ_N
  };
}

// The largest c·Δt/Δx at which symplectic Euler and leapfrog stay bounded, 2c/(ω_max Δx)
// (meaningful when the eigenvalues are imaginary: Boundary::ghost, or paper with h = Δx);
// forward Euler has none: 0.
inline double stable_cfl(const Config& cfg) {
  if (cfg.integrator == sph::Integrator::euler) return 0;
  const double omega_max = sph::spectral_radius(linear_rhs(cfg), 2 * cfg.n);
  return 2 * wave_speed(cfg) / (omega_max * spacing(cfg));
}

// The largest real part of the eigenvalues of linear_rhs, max Re λ [1/s]: zero when every
// eigenvalue is imaginary (Boundary::ghost), positive with the paper's one-sided ends for
// h/Δx > 1, and then no time step is stable. By power iteration (sph::spectral_radius) on the
// one-step map M of leapfrog, zero boundary data, at a quarter of its limit, run over `transits`
// times L/c. Leapfrog is time-reversible: with every eigenvalue ζ of M, 1/ζ is one too, so
// ρ(M) = 1 exactly when the eigenvalues λ are imaginary, and otherwise
// ln ρ(M)/Δt = max |Re λ| / √(1 − (Δt ω/2)²) ≥ max Re λ (the spectrum is ±-symmetric), at most
// 3% above it at Δt·ω_max = 1/2 (to first order in Re λ). The estimate approaches that from
// below, as the growing mode takes time to dominate the neutral ones (N = 51, h/Δx = 1.2, against
// numpy's 0.0168 c/Δx: 7% low over 10 transits, 2% high over 40). v enters M as ρc·v, so that
// the Euclidean norm is the wave energy and the estimate does not swing with the energy's
// exchange between v and σ; what is left of that swing is the noise floor, |estimate| ≤ 0.01 c/L
// over 10 transits with mirror particles (n = 11 … 501; 0.04 c/L at n = 3), falling as 1/transits.
// The paper's ends at h/Δx = 1.1 … 2 (n = 101): 0.7 … 16 c/L. Cost: ~4 ms at n = 101, ~90 ms at 501.
inline double max_growth_rate(Config cfg, double transits = 10) {
  cfg.p0 = 0, cfg.integrator = sph::Integrator::leapfrog;
  if (cfg.method == Method::literal) cfg.method = Method::cspm;
  cfg.cfl = 0.25 * stable_cfl(cfg);
  const System S(cfg);
  const sph::TwoFields F = S.fields();
  const std::size_t N = cfg.n;
  const double Z = cfg.rho * S.c;  // impedance: ρc·v is a stress
  Vec v(N), sigma(N);
  const auto M = [&](const Vec& in, Vec& out) {
    for (std::size_t I = 0; I < N; ++I) v[I] = in[I] / Z, sigma[I] = in[N + I];
    v.back() = 0, sigma[0] = 0;  // prescribed values carry no unknown
    sph::step(cfg.integrator, F, 0, S.dt, v, sigma);
    out.resize(2 * N);
    for (std::size_t I = 0; I < N; ++I) out[I] = Z * v[I], out[N + I] = sigma[I];
  };
  // each iteration of sph::spectral_radius applies M twice: 2·iterations·Δt = transits·L/c
  const int iterations = int(std::ceil(transits * cfg.L / (2 * S.dt * S.c)));
  return std::log(sph::spectral_radius(M, 2 * N, std::max(iterations, 10))) / S.dt;
}

// The likely reason a run grew, in words a user can act on.
inline std::string blowup_cause(const Config& cfg) {
  if (cfg.integrator == sph::Integrator::euler)
    return "forward Euler is unstable on an undamped wave for any dt; use --integrator symplectic or leapfrog";
  const double limit = stable_cfl(cfg);
  if (cfg.cfl > limit) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "dt above the stability limit c*dt/dx <= %.4g (dt*omega_max <= 2) at h/dx = %g; lower --cfl",
                  limit, cfg.h_ratio);
    return buf;
  }
  if (cfg.boundary == Boundary::paper)
    return "the paper's one-sided end rows give eigenvalues with positive real part for h/dx > 1, a growth no dt "
           "removes; use --boundary ghost (or --h-ratio 1)";
  if (cfg.cfl > 0.99 * limit)
    return "dt at the stability limit: the predicted limit comes from power iteration, which over-estimates it "
           "slightly (up to 0.1%); lower --cfl";
  return "growth with a stable integrator, a dt below the limit and ghost boundaries: not expected";
}

// ---------------------------------------------------------------------------------------
struct Snapshot {
  double t;        // time of the step nearest the requested one [s]
  Vec sigma, v;    // at every particle [Pa], [m/s]
};
struct Result {
  Vec x;                         // particle positions [m]
  double dt = 0;                 // time step [s]
  std::size_t steps = 0;         // steps taken
  // The history at the probe, one entry per time level n = 0..steps (t = n·dt):
  Vec t, sigma, sigma_exact, sigma_modal;  // [s], [Pa] (the numerical σ linearly interpolated
                                           // between the two particles around the probe)
  std::vector<Snapshot> snapshots;
  double l1 = 0, l1_modal = 0;   // relative L1 error at the probe over all levels,
                                 // Σ|σ − σ_exact| / Σ|σ_exact| (modal: with cfg.modes modes)
  double max_probe = 0;          // largest |σ| at the probe [Pa] (exact: |p0|)
  double max_bar = 0;            // largest |σ| anywhere on the bar [Pa] (exact: 2|p0|, fixed end)
  bool blew_up = false;          // the run stopped at the first sign of growth
  std::size_t blowup_step = 0;   // the step after which |σ| > blowup·|p0| or not finite (or, for
                                 // forward Euler, the energy 1.5 times its value after the pulse)
  double blowup_time = 0;        // its time [s]
};

// Marches Eq. 13 from rest to cfg.t_end with a fixed Δt = cfl·Δx/c; stops at the first sign
// of growth. Per step: the integrator's apply() calls, the boundary data and one pass over σ.
inline Result run(const Config& cfg) {
  // 1. The system, built once, and the state at rest (σ_1 = p(0): the pulse starts at t = 0).
  const System S(cfg);
  const sph::TwoFields F = S.fields();
  const std::size_t N = cfg.n;
  Vec v(N, 0), sigma(N, 0), v_rate;  // v_rate: leapfrog's last v̇, reused by the next step
  sigma[0] = p(cfg, 0);

  Result R;
  R.x = S.x, R.dt = S.dt;
  const std::size_t steps = std::size_t(std::floor(cfg.t_end / S.dt * (1 + 1e-12)));

  // 2. The probe: linear interpolation between the particles i and i + 1 around it.
  const std::size_t i = std::min(std::size_t(cfg.probe / S.dx), N - 2);
  const double theta = (cfg.probe - S.x[i]) / S.dx;
  const Modal modal(cfg, cfg.probe, cfg.modes);
  std::vector<std::size_t> snap_steps;
  for (double ts : cfg.snapshots)  // the nearest level; a time past t_end is taken at the last one
    snap_steps.push_back(std::min(steps, std::size_t(std::llround(std::max(0.0, ts) / S.dt))));
  double err = 0, err_modal = 0, norm = 0;
  const double limit = cfg.blowup * std::abs(cfg.p0);
  double energy_after_pulse = 0;  // forward Euler's growth test (below)

  // 3. March; record each level n = 0..steps.
  R.t.reserve(steps + 1), R.sigma.reserve(steps + 1), R.sigma_exact.reserve(steps + 1);
  for (std::size_t n = 0;; ++n) {
    const double t = double(n) * S.dt;
    double largest = 0;
    bool grown = false;
    for (double s : sigma) grown |= !(std::abs(s) <= limit), largest = std::max(largest, std::abs(s));  // NaN: grown
    // Forward Euler multiplies each mode's energy by 1 + (ωΔt)² every step: at a small Δt it
    // grows slowly and can stay under the amplitude test for the whole run. The energy
    // ½ Σ H (ρv² + σ²/E) (H: the cells) is constant for the bar once the pulse is over, so
    // growth past 1.5 times its value then is the first sign, and the run stops there too.
    if (!grown && cfg.integrator == sph::Integrator::euler && t >= cfg.t_pulse) {
      double energy = 0;
      for (std::size_t I = 0; I < N; ++I)
        energy += (I == 0 || I + 1 == N ? 0.5 : 1.0) * (cfg.rho * v[I] * v[I] + sigma[I] * sigma[I] / cfg.E);
      if (energy_after_pulse == 0) energy_after_pulse = energy;
      grown = energy > 1.5 * energy_after_pulse;
    }
    if (grown) {
      R.blew_up = true, R.blowup_step = n, R.blowup_time = t;
      break;
    }
    R.max_bar = std::max(R.max_bar, largest);
    const double s = (1 - theta) * sigma[i] + theta * sigma[i + 1], s_exact = sigma_images(cfg, cfg.probe, t);
    R.t.push_back(t), R.sigma.push_back(s), R.sigma_exact.push_back(s_exact);
    R.max_probe = std::max(R.max_probe, std::abs(s));
    err += std::abs(s - s_exact), norm += std::abs(s_exact);
    if (cfg.modes > 0) {
      R.sigma_modal.push_back(modal(t));
      err_modal += std::abs(R.sigma_modal.back() - s_exact);
    }
    for (std::size_t k = 0; k < snap_steps.size(); ++k)
      if (snap_steps[k] == n) R.snapshots.push_back({t, sigma, v});
    if (n == steps) break;
    sph::step(cfg.integrator, F, t, S.dt, v, sigma, v_rate);
    R.steps = n + 1;
  }
  R.l1 = norm > 0 ? err / norm : 0;
  R.l1_modal = norm > 0 ? err_modal / norm : 0;
  return R;
}

}  // namespace bar
