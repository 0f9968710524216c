// bar.hpp — the stress wave in an elastic bar, Sec. 5.1 and Fig. 4 of the paper.
//
//   Eq. 13  v̇ = σ_,x / ρ,   σ̇ = E v_,x        (v and σ both carried on the particles)
//   Eq. 14  c = √(E/ρ); E = 227 GPa, ρ = 7800 kg/m³, L = 0.1 m; at rest at t = 0;
//           σ(0, t) = p(t) = −1 GPa for 0 ≤ t < 5.561 µs (compression is negative), Δt = 0.3 Δx/c
//           (beyond the paper, --pulse smooth: p(t) = p0 sin²(πt/T) on the same 0 ≤ t < T, a pulse
//           whose exact solution is smooth enough to show each method's order; the square one
//           is a step, and every method converges in L1 at order ½ or below on it)
//   Eq. 15  fixed at x = L: v(L, t) = 0; free at x = 0 once the pulse is over: σ(0, t) = 0.
//
// The scene only: its parameters (Config), exact solutions (images, modal sum), the assembled
// system (System) and run(); its stability is examples/spectrum.hpp. Nothing here writes a file.
// Boundaries: paper — the end particle carries the prescribed value (σ_1 = p(t), v_N = 0), the
// rows near the ends are one-sided; ghost — mirror particles (sph::assemble): σ odd about p(t)
// and v even at x = 0, v odd about 0 and σ even at x = L (the wave equation's reflection
// principle: σ_,xx = p̈/c² = 0 at x = 0, σ_,x = ρ v̇ = 0 at x = L). Why ghost is the default
// (docs/stability.md): the paper's one-sided rows give eigenvalues with positive real part for
// every h/Δx > 1, a growth no Δt removes; with mirrors on a uniform layout the rows obey
// summation by parts, H_v D_σ = −(H_σ D_v)ᵀ (H the cells): the energy ½ Σ H (ρv² + σ²/E) is kept.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include "fast.hpp"
#include "methods.hpp"
#include "riemann.hpp"
#include "sph.hpp"

namespace bar {

using sph::Vec;

enum class Pulse {
  square,  // p0 on [0, T): the paper's
  smooth   // p0 sin²(πt/T) on [0, T): the same length and peak, continuous with its first derivative
};

enum class Boundary {
  paper,  // end particle carries the value; one-sided sums (unstable for h/Δx > 1)
  ghost   // mirror particles: odd about a prescribed value, even for a zero slope (default)
};

struct Config {
  // The scene, Eq. 14–15 (SI units).
  double E = 227e9;           // Young's modulus [Pa]
  double rho = 7800;          // density [kg/m³]
  double L = 0.1;             // length of the bar [m]
  double p0 = -1e9;           // stress applied at x = 0 during the pulse [Pa] (compression < 0)
  double t_pulse = 5.561e-6;  // pulse duration [s] (0.3 L/c)
  Pulse pulse = Pulse::square;  // its shape (square: the paper's)
  // The discretisation.
  std::size_t n = 501;        // particles on [0, L], both ends included (the paper's 501 nodes)
  methods::Layout layout;     // where they sit (uniform)
  double h_ratio = 1.2;       // smoothing length h/Δx, Δx the mean spacing
  sph::Kernel kernel = sph::cubic;  // Eq. 4
  std::string method = "cspm";      // σ_,x and v_,x: Eq. 10, another of methods::dx_names(), or "riemann"
  std::string limiter = "mc";       // riemann: its slope limiter (riemann.hpp)
  bool primitive = false;           // riemann: limit σ and v instead of σ ∓ ρc v (riemann.hpp)
  double viscosity = 0;             // α of the artificial viscosity (System::viscous_pairs); 0: none
  double cfl = 0.3;           // c·Δt/Δx (the paper's Δt = 0.3 Δx/c)
  double t_end = 150e-6;      // end of the run [s] (≈ 8 transits L/c)
  sph::Integrator integrator = sph::Integrator::leapfrog;  // bounded and 2nd order
  Boundary boundary = Boundary::ghost;
  // What to record.
  double probe = 0.05;        // where the stress history is taken [m] (mid-bar)
  int modes = 100;            // fixed–free modes in the modal reference (0: skip it)
  Vec snapshots;              // times [s] at which the whole bar is kept (nearest step)
  double blowup = 10;         // stop when |σ| > blowup·|p0| or σ is not finite
};

inline double wave_speed(const Config& cfg) { return std::sqrt(cfg.E / cfg.rho); }  // Eq. 14
inline double spacing(const Config& cfg) { return cfg.L / double(cfg.n - 1); }        // mean Δx
inline double time_step(const Config& cfg) { return cfg.cfl * spacing(cfg) / wave_speed(cfg); }
const double pi = 3.14159265358979323846;
// The applied stress history p(t) of Eq. 14: p0 on [0, t_pulse) (smooth: p0 sin²(πt/t_pulse)
// there), zero before and after.
inline double p(const Config& cfg, double t) {
  if (!(t >= 0 && t < cfg.t_pulse)) return 0.0;
  if (cfg.pulse == Pulse::square) return cfg.p0;
  const double s = std::sin(pi * t / cfg.t_pulse);
  return cfg.p0 * s * s;
}
inline const char* pulse_name(Pulse P) { return P == Pulse::square ? "square" : "smooth"; }

// ---------------------------------------------------------------------------------------
// Exact solution by the method of images (d'Alembert): the incident wave p(t − x/c), its
// reflection at the fixed end with the same sign (the stress doubles where they overlap),
// at the free end with the opposite sign (compression returns as tension), and so on:
//   σ(x, t) = Σ_{n≥0} (−1)^n [p(t − (2nL + x)/c) + p(t − (2(n+1)L − x)/c)].
// The pulse lasts t_pulse, so only the images that arrived less than t_pulse ago are nonzero:
// the sum starts at the first of them (a constant number of terms at any t, however late).
inline long first_image(const Config& cfg, double x, double t) {
  const double c = wave_speed(cfg), L = cfg.L;
  return std::max(0L, long(std::floor((c * (t - cfg.t_pulse) - x - 2 * L) / (2 * L))));
}
inline double sigma_images(const Config& cfg, double x, double t) {
  const double c = wave_speed(cfg), L = cfg.L;
  double sum = 0;
  for (long n = first_image(cfg, x, t); (2 * n * L + x) / c <= t; ++n)  // later images have not arrived yet
    sum += (n % 2 ? -1 : 1) * (p(cfg, t - (2 * n * L + x) / c) + p(cfg, t - (2 * (n + 1) * L - x) / c));
  return sum;
}

// A right-going wave carries v = −σ/(ρc), a left-going one v = +σ/(ρc):
//   v(x, t) = (1/ρc) Σ_{n≥0} (−1)^n [−p(t − (2nL + x)/c) + p(t − (2(n+1)L − x)/c)].
inline double v_images(const Config& cfg, double x, double t) {
  const double c = wave_speed(cfg), L = cfg.L;
  double sum = 0;
  for (long n = first_image(cfg, x, t); (2 * n * L + x) / c <= t; ++n)
    sum += (n % 2 ? -1 : 1) * (-p(cfg, t - (2 * n * L + x) / c) + p(cfg, t - (2 * (n + 1) * L - x) / c));
  return sum / (cfg.rho * c);
}

// Modal superposition (the paper's SAP2000 check, undamped), in closed form. Fixed–free modes
// φ_n = cos(k_n x), k_n = (2n − 1)π/(2L); Eq. 13 tested with φ_n gives q̈_n + ω_n² q_n = −2p(t)/(ρL),
// ω_n = c k_n, and Duhamel's integral gives, with t1 = min(t, t_pulse),
//   σ(x, t) = Σ_n (2/(L k_n)) sin(k_n x) ∫_0^t1 p(τ) ω_n sin ω_n(t − τ) dτ;
// for the square pulse the integral is p0 [cos ω_n(t − t1) − cos ω_n t], for the smooth one
// (p = p0 (1 − cos ντ)/2, ν = 2π/t_pulse) that minus (p0 ω_n/4) Σ_± ∫_0^t1 sin(ω_n t − (ω_n ± ν)τ) dτ.
// It tends to the images as the modes grow, slowly (terms ~ 1/n: every mode vanishes at x = 0,
// where σ = p(t)); the square pulse also rings near its fronts, the smooth one does not.
struct Modal {
  Vec a, omega;  // a_n = (2 p0/(L k_n)) sin(k_n x), ω_n = c k_n
  double t_pulse;
  Pulse pulse;
  Modal(const Config& cfg, double x, int modes) : t_pulse(cfg.t_pulse), pulse(cfg.pulse) {
    for (int n = 1; n <= modes; ++n) {
      const double k = (2 * n - 1) * pi / (2 * cfg.L);
      a.push_back(2 * cfg.p0 / (cfg.L * k) * std::sin(k * x));
      omega.push_back(wave_speed(cfg) * k);
    }
  }
  // ∫_0^t1 sin(A − bτ) dτ, with its series where b·t1 is too small to divide by
  static double sin_integral(double A, double b, double t1) {
    if (std::abs(b * t1) < 1e-4) return std::sin(A) * t1 - std::cos(A) * b * t1 * t1 / 2;
    return (std::cos(A - b * t1) - std::cos(A)) / b;
  }
  double operator()(double t) const {
    if (t <= 0) return 0;
    const double t1 = std::min(t, t_pulse), nu = 2 * pi / t_pulse;
    double sigma = 0;
    for (std::size_t n = 0; n < a.size(); ++n) {
      const double w = omega[n];
      double I = std::cos(w * (t - t1)) - std::cos(w * t);  // ∫ ω sin ω(t − τ) dτ over [0, t1]
      if (pulse == Pulse::smooth)
        I = I / 2 - w / 4 * (sin_integral(w * t, w - nu, t1) + sin_integral(w * t, w + nu, t1));
      sigma += a[n] * I;
    }
    return sigma;
  }
};

// ---------------------------------------------------------------------------------------
// The two derivatives of Eq. 13 on the scene's particles, the chosen method with the chosen
// ends: D_σ for σ_,x (its datum p(t) at x = 0) and D_v for v_,x (its datum 0 at x = L). With
// mirrors they differ in the folds: σ odd about p(t) | even, v even | odd about 0. The paper's
// one-sided rows, and sbp and sbp2, which close their ends themselves (summation by parts on the real
// particles with the end values imposed keeps the energy exactly; mirrors would not), give one
// operator for both.
enum class Field { sigma, v };
inline bool one_operator(const Config& cfg) { return cfg.boundary == Boundary::paper || methods::own_ends(cfg.method); }
inline sph::Operator derivative(const Config& cfg, const Vec& x, Field f, Vec* norm = nullptr) {
  const sph::Builder D = methods::dx_builder(cfg.method);
  const double h = cfg.h_ratio * spacing(cfg);
  if (methods::own_ends(cfg.method)) {  // the operator and its norm H, from one construction
    const sph::Particles P(x, h, cfg.kernel);
    methods::SBP S = cfg.method == "sbp2" ? methods::sbp2(P) : methods::sbp(P);
    if (norm) *norm = std::move(S.H);
    return std::move(S.D);
  }
  if (norm) *norm = sph::Particles(x, h, cfg.kernel).dx;  // the cells
  if (one_operator(cfg)) return D(sph::Particles(x, h, cfg.kernel));
  using sph::Reflect;
  return f == Field::sigma ? methods::with_mirrors(cfg.method, D, x, h, cfg.kernel, Reflect::odd, Reflect::even)
                           : methods::with_mirrors(cfg.method, D, x, h, cfg.kernel, Reflect::even, Reflect::odd);
}
inline std::pair<sph::Operator, sph::Operator> derivatives(const Config& cfg, const Vec& x) {
  sph::Operator D_sigma = derivative(cfg, x, Field::sigma);
  return {D_sigma, one_operator(cfg) ? D_sigma : derivative(cfg, x, Field::v)};
}

// The assembled semi-discrete system of Eq. 13, built once (the particles do not move).
inline bool is_riemann(const Config& cfg) { return cfg.method == "riemann"; }

// Artificial viscosity (--viscosity α, Monaghan's idea for the linear bar on fixed particles):
// the kick gains ν (v_,xx) over the pairs that approach each other, (v_J − v_I)(x_J − x_I) < 0,
// ν = α h c / 6 (TrixiParticles' αhc/(2d + 4) in d = 1), v_,xx in the pair form of Eq. 12's
// family, Σ_J 2 (v_J − v_I) |∂w_IJ/∂x| Δx_J / |x_J − x_I| (exact for quadratics on a uniform
// interior). Each pair's term is symmetric with the cells as weights, so it only removes energy:
// ν Σ_pairs 2|∂w/∂x| Δx_I Δx_J (v_J − v_I)²/r ≥ 0. Real particles only (no mirrors: no flux
// through an end). With α = 0 none of it runs: the scheme is the one without, bit for bit.
struct ViscousPair {
  std::size_t I, J;
  double k;  // ν · 2|∂w_IJ/∂x| / r_IJ, times Δx_J for I's rate and Δx_I for J's
};

class System {
 public:
  Config cfg;
  double c, dt;
  Vec x;                         // particle positions [m]
  fast::Operator A_v, A_sigma;   // D_σ/ρ and E·D_v: the whole per-step work (not for riemann)
  double omega_bound = 0;        // Gershgorin: every frequency ω ≤ √(‖D_σ/ρ‖∞ ‖E D_v‖∞)
  mutable double sigma_max = 0;  // max |σ| as the last drift left it (nan if any is not finite)
  std::vector<ViscousPair> viscous;  // --viscosity > 0 only
  Vec cells;                          // Δx_I (the viscosity's weights)
  std::unique_ptr<riemann::Acoustic> upwind;  // --method riemann
  // The energy ledger (run): the norm of the energy ½ Σ H (ρv² + σ²/E) (sbp's H, the cells
  // otherwise), and how p enters each row of the kick: its coefficient of σ_1 (= p) plus its
  // datum weight bL (mirrors), row by row from the first.
  Vec norm, p_weight;

  explicit System(const Config& cfg_)
      : cfg(cfg_), c(wave_speed(cfg_)), dt(time_step(cfg_)), x(cfg_.layout.on(0, cfg_.L, cfg_.n)) {
    if (cfg.viscosity > 0) viscous_pairs();
    if (is_riemann(cfg)) {  // no operator: faces between neighbours (riemann.hpp)
      const Config& C = cfg;
      upwind = std::make_unique<riemann::Acoustic>(x, cfg.rho, cfg.E, riemann::limiter_named(cfg.limiter),
                                                   [&C](double t) { return p(C, t); });
      upwind->primitive = cfg.primitive;
      norm = upwind->H;
      sigma_max = NAN;  // the level scans σ itself
      return;
    }
    // One operator at a time, each kept only in its fast form: at 10⁶ particles a full operator
    // is 48 MB, so the peak holds one of them, not two.
    sph::Operator D = derivative(cfg, x, Field::sigma, &norm);
    const double g_v = methods::gershgorin_bound(D.scale(1 / cfg.rho));
    A_v = fast::Operator(D);
    // (the rows that can read σ_1 lie within a window's width of it; an end row's window may
    // start past it, as when its coefficient of σ_1 vanishes)
    for (std::size_t I = 0; I < std::min(D.rows(), 2 * D.width + D.bL.size()); ++I)
      p_weight.push_back((D.first[I] == 0 ? D.c[I * D.width] : 0) + (I < D.bL.size() ? D.bL[I] : 0));
    if (!one_operator(cfg)) D = sph::Operator(), D = derivative(cfg, x, Field::v);  // the first freed before
    D.scale(one_operator(cfg) ? cfg.rho * cfg.E : cfg.E);                          // D_v·E
    const double g_sigma = methods::gershgorin_bound(D);
    A_sigma = fast::Operator(D);
    omega_bound = std::sqrt(g_v * g_sigma);  // ρ(M)² = ρ(M²) ≤ ‖A_v A_σ‖∞ for M = [[0, A_v], [A_σ, 0]]
  }
  System(const System&) = delete;  // fields() refers to *this
  System& operator=(const System&) = delete;

  void viscous_pairs() {
    const sph::Particles P(x, cfg.h_ratio * spacing(cfg), cfg.kernel);
    const double nu = cfg.viscosity * P.h * c / 6;
    cells = P.dx;
    for (std::size_t I = 0; I < x.size(); ++I)
      for (std::size_t J = I + 1; J < P.neighbours(I).second; ++J)
        viscous.push_back({I, J, nu * 2 * std::abs(P.dw_dx(I, J)) / (x[J] - x[I])});
  }
  // v += a ν v_,xx over the approaching pairs (from the v the kick starts with).
  void viscous_kick(double a, Vec& v) const {
    thread_local Vec dv;
    dv.assign(v.size(), 0);
    for (const ViscousPair& q : viscous) {
      const double dvel = v[q.J] - v[q.I];
      if (dvel >= 0) continue;  // x_J > x_I: approaching when v_J < v_I
      dv[q.I] += q.k * cells[q.J] * dvel;
      dv[q.J] -= q.k * cells[q.I] * dvel;
    }
    for (std::size_t I = 0; I < v.size(); ++I) v[I] += a * dv[I];
  }

  // Eq. 13 as sph::march takes it: p = v, q = σ; the kick v += a·σ_,x/ρ with σ(0) = p(t)
  // entering the mirrors, the drift σ += a·E v_,x; the end particles carry the data (Eq. 14–15).
  sph::TwoFields fields() const {
    sph::TwoFields S;
    S.kick = [this](double t, const Vec& sigma, double a, Vec& v) {
      if (!viscous.empty()) viscous_kick(a, v);
      A_v.apply_add(sigma, v, a, p(cfg, t), 0);
    };
    S.drift = [this](double, const Vec& v, double a, Vec& sigma) { sigma_max = A_sigma.apply_add_max(v, sigma, a, 0, 0); };
    S.fix_p = [](double, Vec& v) { v.back() = 0; };                     // fixed at x = L
    S.fix_q = [this](double t, Vec& sigma) { sigma[0] = p(cfg, t); };  // σ(0, t) = p(t)
    return S;
  }
};

// ---------------------------------------------------------------------------------------
struct Snapshot { double t; Vec sigma, v; };  // the bar at the level nearest a requested time [s], [Pa], [m/s]
struct Result {
  Vec x;                         // particle positions [m]
  double dt = 0;                 // time step [s]
  std::size_t steps = 0;         // steps taken
  Vec t, sigma, sigma_exact, sigma_modal;  // at the probe, one entry per level n·dt (σ interpolated)
  std::vector<Snapshot> snapshots;
  double l1 = 0, l1_modal = 0;   // Σ|σ − σ_exact| / Σ|σ_exact| over the levels (modal: its own)
  double max_probe = 0;          // largest |σ| at the probe [Pa] (exact: |p0|)
  double max_bar = 0;            // largest |σ| anywhere on the bar [Pa] (exact: 2|p0|, fixed end)
  // The energy ledger (leapfrog and riemann; docs/findings.md, finding 9), per unit area [J/m²]:
  // energy at the start and the end, the work done on the bar through its ends, the energy the
  // scheme removed (work − change), and the least removed in one step (< 0: the step made some).
  bool ledger = false, energy_grew = false;  // energy_grew: stopped by the ledger's guard
  double energy_start = 0, energy_end = 0, work = 0, dissipated = 0, least_step = INFINITY;
  bool blew_up = false;          // the run stopped at the first sign of growth
  std::size_t blowup_step = 0;   // the level at which |σ| > blowup·|p0| or not finite (forward
  double blowup_time = 0;        // Euler: or the energy 1.5 times its value after the pulse) [s]
};

// Marches Eq. 13 from rest to cfg.t_end with a fixed Δt = cfl·Δx/c (`steps` steps: the caller
// has checked floor(t_end/Δt) is representable); stops at the first sign of growth.
// on_level(n), when given, is called at every level (a progress display).
inline Result run(const System& S, std::size_t steps, const std::function<void(std::size_t)>& on_level = {}) {
  const Config& cfg = S.cfg;  // 1. The state at rest (σ_1 = p(0): the pulse starts at t = 0).
  const std::size_t N = cfg.n;
  Vec v(N, 0), sigma(N, 0);
  if (!is_riemann(cfg)) sigma[0] = p(cfg, 0);  // riemann: p enters through the face at x = 0
  Result R;
  R.x = S.x;
  R.dt = S.dt;
  // 2. The probe: linear interpolation between the particles i and i + 1 around it.
  const std::size_t i = std::min(std::size_t(std::upper_bound(S.x.begin(), S.x.end(), cfg.probe) - S.x.begin()), N - 1) - 1;
  const double theta = (cfg.probe - S.x[i]) / (S.x[i + 1] - S.x[i]);
  const Modal modal(cfg, cfg.probe, cfg.modes);
  std::vector<std::size_t> snap_steps;
  for (double ts : cfg.snapshots) snap_steps.push_back(std::min(steps, std::size_t(std::llround(std::max(0.0, ts) / S.dt))));
  double err = 0, err_modal = 0, norm = 0, energy_after_pulse = 0;
  const double limit = cfg.blowup * std::abs(cfg.p0);
  const bool staggered = cfg.integrator == sph::Integrator::leapfrog && !is_riemann(cfg);
  std::vector<Snapshot> pending;  // leapfrog: v^n is the mean of v^{n−1/2} and v^{n+1/2}
  // The energy ledger. Leapfrog (staggered: at level n ≥ 1 v is v^{n−½}) changes the modified
  // energy E^n = ρ/2 Σ H v^{n−½} v^{n+½} + Σ H (σ^n)²/(2E) by exactly the work of the datum,
  //   E^{n+1} − E^n = Δt ρ/2 (p^n + p^{n+1}) Σ_I H_I w_I v_I^{n+½} + H_1 ((p^{n+1})² − (p^n)²)/(2E),
  // w_I how p enters row I of the kick (its coefficient of σ_1 = p, plus the mirrors' datum
  // weight), for any scheme whose rows are skew in H away from the data, ρ H A_v = −(H A_σ)ᵀ/E
  // on the columns σ_2 … σ_N and the rows v_1 … v_{N−1} (summation by parts: sbp, sbp2 on any
  // layout, the mirrors on a uniform one; σ_1's own row, replaced by p, cancels out of the sum).
  // What the ledger calls dissipated is that work minus the change: zero to round-off for those
  // schemes, > 0 for viscosity. For a scheme not skew in H (the paper's ends, cspm or fd off the
  // lattice) the number is only the energy's departure from the work, of either sign: H is not
  // what such a scheme keeps. A growth shows anyway, as an energy far beyond the work: every
  // 32nd level (every level with viscosity or riemann) the run stops once the energy exceeds
  // twice the energy at the start plus the work done so far (the guard of the square pulse
  // with the paper's ends, which peaks at 8 GPa by 78 µs, below the 10 GPa amplitude test).
  // riemann: E = ½ Σ H (ρv² + σ²/E) at each level and the work its own quadrature of p's power.
  const bool ledger_lf = staggered, ledger_rk = is_riemann(cfg);
  const bool per_step = ledger_rk || (ledger_lf && !S.viscous.empty());  // the least step's too
  R.ledger = ledger_lf || ledger_rk;
  double energy_prev = 0, step_work = 0;
  Vec w;  // leapfrog: v^{n+½} from v^{n−½}
  const double* H = S.norm.data();
  const auto energy_leapfrog = [&](const Vec& v_half, const Vec& sig, double t) {
    w = v_half;
    if (!S.viscous.empty()) S.viscous_kick(S.dt, w);
    S.A_v.apply_add(sig, w, S.dt, p(cfg, t), 0);
    w.back() = 0;
    double e = 0;
    for (std::size_t I = 0; I < N; ++I) e += H[I] * (0.5 * cfg.rho * v_half[I] * w[I] + sig[I] * sig[I] / (2 * cfg.E));
    return e;
  };
  const auto energy_plain = [&](const Vec& v_, const Vec& sig) {
    double e = 0;
    for (std::size_t I = 0; I < N; ++I) e += H[I] * (0.5 * cfg.rho * v_[I] * v_[I] + sig[I] * sig[I] / (2 * cfg.E));
    return e;
  };
  const auto work_leapfrog = [&](const Vec& v_half, double t0, double t1) {  // the step t0 → t1
    const double p0 = p(cfg, t0), p1 = p(cfg, t1);
    double response = 0;
    for (std::size_t I = 0; I < S.p_weight.size(); ++I) response += H[I] * S.p_weight[I] * v_half[I];
    return S.dt * cfg.rho / 2 * (p0 + p1) * response + H[0] * (p1 * p1 - p0 * p0) / (2 * cfg.E);
  };
  // 3. March; at each level n = 0..steps check for growth, record the probe and the snapshots.
  const auto stop = [&](std::size_t n, double t, bool by_energy) {  // the run stops at level n
    R.blew_up = true;
    R.energy_grew = by_energy;
    R.blowup_step = n;
    R.blowup_time = t;
    return false;
  };
  const auto level = [&](std::size_t n, double t, const Vec& v_, const Vec& sigma_) {
    for (Snapshot& s : pending) {  // leapfrog's v^n, now that v^{n+1/2} is here
      for (std::size_t I = 0; I < N; ++I) s.v[I] = (s.v[I] + v_[I]) / 2;
      R.snapshots.push_back(std::move(s));
    }
    pending.clear();
    // max |σ|: the drift that made this level found it while writing σ (no pass of its own), bar σ_1 = p(t)
    double largest = std::max(S.sigma_max, std::abs(sigma_[0]));
    if (n == 0 || S.sigma_max != S.sigma_max) largest = fast::max_abs(sigma_);
    bool grown = !(largest <= limit);  // nan: grown
    // Forward Euler multiplies each mode's energy by 1 + (ωΔt)² a step: at a small Δt it can stay
    // under the amplitude test for the whole run. The energy ½ Σ H (ρv² + σ²/E) (H: the cells) is
    // constant once the pulse is over, so growth past 1.5 times its value then stops the run too.
    if (!grown && cfg.integrator == sph::Integrator::euler && t >= cfg.t_pulse) {
      double energy = 0;
      for (std::size_t I = 0; I < N; ++I)
        energy += (S.x[std::min(I + 1, N - 1)] - S.x[I == 0 ? 0 : I - 1]) * (cfg.rho * v_[I] * v_[I] + sigma_[I] * sigma_[I] / cfg.E);
      if (energy_after_pulse == 0) energy_after_pulse = energy;
      grown = energy > 1.5 * energy_after_pulse;
    }
    if (grown) return stop(n, t, false);
    if (R.ledger) {  // the energy ledger (above)
      double energy = NAN, W = 0;
      if (ledger_rk) {
        energy = energy_plain(v_, sigma_);
        W = step_work;
        step_work = 0;
      } else if (n == 0) {  // E⁰: v^{±½} = ±(Δt/2) g, g = A_v σ⁰ + bL p⁰ (v⁰ = 0)
        Vec& g = w;  // (w's memory, needed later anyway: a fresh array is a first touch at 10⁶)
        g.assign(N, 0);
        S.A_v.apply_add(sigma_, g, 1, p(cfg, t), 0);
        g.back() = 0;
        energy = 0;
        for (std::size_t I = 0; I < N; ++I) energy += H[I] * (-0.5 * cfg.rho * S.dt * S.dt / 4 * g[I] * g[I] + sigma_[I] * sigma_[I] / (2 * cfg.E));
      } else {
        W = work_leapfrog(v_, t - S.dt, t);
        if (per_step || n == steps || n % 32 == 0) energy = energy_leapfrog(v_, sigma_, t);
      }
      if (n == 0) R.energy_start = energy_prev = energy;
      R.work += W;
      if (n > 0 && energy == energy) {
        if (per_step) R.least_step = std::min(R.least_step, W - (energy - energy_prev));
        energy_prev = energy;
        if (energy > 2 * (std::abs(R.energy_start) + std::max(R.work, 0.0)))
          return stop(n, t, true);
      }
      if (n == steps) {
        R.energy_end = energy;
        R.dissipated = R.work - (R.energy_end - R.energy_start);
      }
    }
    R.max_bar = std::max(R.max_bar, largest);
    const double s = (1 - theta) * sigma_[i] + theta * sigma_[i + 1], s_exact = sigma_images(cfg, cfg.probe, t);
    R.t.push_back(t), R.sigma.push_back(s), R.sigma_exact.push_back(s_exact);
    R.max_probe = std::max(R.max_probe, std::abs(s));
    err += std::abs(s - s_exact);
    norm += std::abs(s_exact);
    if (cfg.modes > 0) R.sigma_modal.push_back(modal(t)), err_modal += std::abs(R.sigma_modal.back() - s_exact);
    for (std::size_t k = 0; k < snap_steps.size(); ++k)
      if (snap_steps[k] == n) (staggered && n > 0 ? pending : R.snapshots).push_back({t, sigma_, v_});
    R.steps = n;
    if (on_level) on_level(n);
    return true;
  };
  if (S.upwind) {  // riemann: three-stage Runge–Kutta steps, each level after its step
    for (std::size_t n = 0; level(n, double(n) * S.dt, v, sigma) && n < steps; ++n) {
      S.upwind->step(double(n) * S.dt, S.dt, v, sigma, &step_work);
      if (!S.viscous.empty()) S.viscous_kick(S.dt, v);
    }
  } else {
    sph::march(cfg.integrator, S.fields(), 0, S.dt, steps, v, sigma, level);
  }
  if (!R.blew_up)
    for (Snapshot& s : pending) s.v = v, R.snapshots.push_back(std::move(s));  // the last level: v is complete
  R.l1 = norm > 0 ? err / norm : 0;
  R.l1_modal = norm > 0 ? err_modal / norm : 0;
  return R;
}
// floor(t_end/Δt) steps, for callers that have checked it is representable.
inline std::size_t steps_to(const Config& cfg) { return std::size_t(std::floor(cfg.t_end / time_step(cfg) * (1 + 1e-12))); }
inline Result run(const Config& cfg) { return run(System(cfg), steps_to(cfg)); }

}  // namespace bar
