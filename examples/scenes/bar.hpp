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
// The scene in the paper's order: its parameters (Config) and the applied stress p(t), the exact
// solutions (images, modal sum), the two derivatives, the assembled system (System), run(), and
// the stable time step. Nothing here writes a file. The bodies are in bar.cpp; the branches the
// paper's run does not take each live in a file named for them: bar_methods.cpp (fd, sbp, sbp2),
// bar_riemann.cpp (the Riemann flux), bar_viscosity.cpp (artificial viscosity), bar_stability.cpp
// (the stable step by power iteration), bar_fast.cpp (the speed layer, for large bars).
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
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "examples/operators/layout.hpp"
#include "examples/support/band_width.hpp"
#include "sph.hpp"

namespace riemann { class Acoustic; }  // --method riemann only: examples/operators/riemann.hpp
namespace fast { class Operator; }     // large bars only: examples/support/fast.hpp, bar_fast.cpp

namespace bar {

using sph::Vec;
const double pi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------
// The parameters (Eq. 14–15) and the applied stress p(t).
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
  std::string method = "cspm";      // σ_,x and v_,x: Eq. 10, or fd, sbp, sbp2 (bar_methods.cpp), riemann
  std::string limiter = "mc";       // riemann: its slope limiter (riemann.hpp)
  bool primitive = false;           // riemann: limit σ and v instead of σ ∓ ρc v (riemann.hpp)
  double viscosity = 0;             // α of the artificial viscosity (bar_viscosity.cpp); 0: none
  double cfl = 0.3;           // c·Δt/Δx (the paper's Δt = 0.3 Δx/c)
  double t_end = 150e-6;      // end of the run [s] (≈ 8 transits L/c)
  sph::Integrator integrator = sph::Integrator::leapfrog;  // bounded and 2nd order
  Boundary boundary = Boundary::ghost;
  // What to record.
  double probe = 0.05;        // where the stress history is taken [m] (mid-bar)
  int modes = 100;            // fixed–free modes in the modal reference (0: skip it)
  Vec snapshots;              // times [s] at which the whole bar is kept (nearest step)
  double blowup = 10;         // stop when |σ| > blowup·|p0| or σ is not finite
  std::size_t fast_from = 1000;  // from this many particles on, the speed layer's operators (System)
};

inline double wave_speed(const Config& cfg) { return std::sqrt(cfg.E / cfg.rho); }  // Eq. 14
inline double spacing(const Config& cfg) { return cfg.L / double(cfg.n - 1); }        // mean Δx
inline double time_step(const Config& cfg) { return cfg.cfl * spacing(cfg) / wave_speed(cfg); }
// The applied stress history p(t) of Eq. 14: p0 on [0, t_pulse) (smooth: p0 sin²(πt/t_pulse)
// there), zero before and after.
inline double p(const Config& cfg, double t) {
  if (!(t >= 0 && t < cfg.t_pulse)) return 0.0;
  if (cfg.pulse == Pulse::square) return cfg.p0;
  const double s = std::sin(pi * t / cfg.t_pulse);
  return cfg.p0 * s * s;
}
inline const char* pulse_name(Pulse P) { return P == Pulse::square ? "square" : "smooth"; }
inline bool is_riemann(const Config& cfg) { return cfg.method == "riemann"; }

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

// The exact work done on the bar per unit area up to time t [J/m²]: the traction −σ(0, t) = −p(t)
// times v(0, t) at the free end (the fixed end does none). While the pulse lasts only the incident
// wave is at x = 0 (its reflection returns after 2L/c, later than t_pulse: 0.3 L/c here), and
// there v = −p/(ρc), so W = ∫ p²/(ρc) dτ over [0, min(t, t_pulse)]: p0² t1/(ρc) for the square
// pulse, p0²/(ρc) [3t1/8 − T sin(2πt1/T)/(4π) + T sin(4πt1/T)/(32π)] for the smooth one.
inline double exact_work(const Config& cfg, double t) {
  const double T = cfg.t_pulse, t1 = std::min(std::max(t, 0.0), T), k = cfg.p0 * cfg.p0 / (cfg.rho * wave_speed(cfg));
  if (cfg.pulse == Pulse::square) return k * t1;
  return k * (3 * t1 / 8 - T * std::sin(2 * pi * t1 / T) / (4 * pi) + T * std::sin(4 * pi * t1 / T) / (32 * pi));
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
// one-sided rows, and sbp and sbp2, which close their ends themselves (summation by parts on the
// real particles with the end values imposed keeps the energy exactly; mirrors would not), give
// one operator for both. norm, when given, receives the norm the scheme's energy is measured in:
// the cells Δx_I, or sbp's H.
enum class Field { sigma, v };
inline bool own_ends(const Config& cfg) { return cfg.method == "sbp" || cfg.method == "sbp2"; }
inline bool one_operator(const Config& cfg) { return cfg.boundary == Boundary::paper || own_ends(cfg); }
sph::Operator derivative(const Config& cfg, const Vec& x, Field f, Vec* norm = nullptr);
// fd, sbp and sbp2 (bar_methods.cpp); the method names the programs offer
sph::Operator derivative_beyond(const Config& cfg, const Vec& x, Field f, Vec* norm);
const std::vector<std::string>& method_names();  // cspm, fd, sbp, sbp2
// sbp2's own smoothing length h/Δx (three neighbours a side: 2.5 for a support of 2h, 2 for 3h),
// what --method sbp2 takes unless --h-ratio is given
double sbp2_h_ratio(const sph::Kernel& K);
inline std::pair<sph::Operator, sph::Operator> derivatives(const Config& cfg, const Vec& x) {
  sph::Operator D_sigma = derivative(cfg, x, Field::sigma);
  return {D_sigma, one_operator(cfg) ? D_sigma : derivative(cfg, x, Field::v)};
}

// Artificial viscosity (--viscosity α; bar_viscosity.cpp): one approaching pair of particles.
struct ViscousPair {
  std::size_t I, J;
  double k;  // ν · 2|∂w_IJ/∂x| / r_IJ, times H_J for I's rate and H_I for J's (H: System::norm)
};

// The assembled semi-discrete system of Eq. 13, built once (the particles do not move).
// The speed layer enters here, and only here: from fast_from particles on, each operator is kept
// as a fast::Operator instead (bar_fast.cpp, examples/support/fast.hpp), which computes what
// sph::Operator::apply_add computes (to round-off; tests/test_fast.cpp) but stores a uniform
// layout's equal interior rows once, so that a step at 10⁶ particles streams a few kB of
// coefficients instead of 50 MB. Below (Config::fast_from), at the paper's 501 particles, the
// core's sph::Operator marches them: what a reader of the scene sees is what runs.
class System {
 public:
  Config cfg;
  double c, dt;
  Vec x;                         // particle positions [m]
  sph::Operator A_v, A_sigma;    // D_σ/ρ and E·D_v: the whole per-step work (not for riemann)
  std::shared_ptr<const fast::Operator> fast_v, fast_sigma;  // the same, from cfg.fast_from particles on
  double omega_bound = 0;        // Gershgorin: every frequency ω ≤ √(‖D_σ/ρ‖∞ ‖E D_v‖∞)
  mutable double sigma_max = 0;  // max |σ| as the last drift left it (nan if any is not finite)
  std::vector<ViscousPair> viscous;  // --viscosity > 0 only (its volumes: norm, below)
  std::shared_ptr<riemann::Acoustic> upwind;  // --method riemann (bar_riemann.cpp)
  // The energy ledger (run): the norm of the energy ½ Σ H (ρv² + σ²/E) (sbp's H, the cells
  // otherwise), and how p enters each row of the kick: its coefficient of σ_1 (= p) plus its
  // datum weight bL (mirrors), row by row from the first.
  Vec norm, p_weight;

  // Builds both operators (bar.cpp).
  explicit System(const Config& cfg_);
  System(const System&) = delete;  // fields() refers to *this
  System& operator=(const System&) = delete;

  // out += a·(A_v σ + bL g), g the datum p(t), through whichever form of A_v is kept.
  void apply_v(const Vec& sigma, Vec& out, double a, double g = 0) const;
  // σ += a·A_σ v; returns max |σ_I| over the rows (nan when one is not finite).
  double apply_sigma(const Vec& v, Vec& sigma, double a) const;

  void build_riemann();  // the faces instead of operators (bar_riemann.cpp)
  void viscous_pairs();  // the approaching pairs' coefficients (--viscosity > 0)
  // v += a ν v_,xx over the approaching pairs (bar_viscosity.cpp).
  void viscous_kick(double a, Vec& v) const;
  // Δt ρ(−N) of the viscous step (a bound, attained on a uniform interior): at most 2, or the
  // viscosity makes energy and the explicit viscous step itself grows (bar_viscosity.cpp).
  double viscous_number() const;
  // The kick of Eq. 13, v += a·σ_,x/ρ with σ(0) = p(t) entering the mirrors; with viscosity, split
  // in halves around the viscous step (so that it only removes the energy leapfrog keeps).
  void kick(double t, const Vec& sigma, double a, Vec& v) const;
  // Eq. 13 as sph::march takes it: p = v, q = σ; the kick v += a·σ_,x/ρ with σ(0) = p(t)
  // entering the mirrors, the drift σ += a·E v_,x; the end particles carry the data (Eq. 14–15).
  sph::TwoFields fields() const;
};

// bar_fast.cpp: D in fast form, and out += a·(F u + bL g) through it (returning max |out_I|, nan
// when one is not finite, if track; else 0).
std::shared_ptr<const fast::Operator> fast_form(const sph::Operator& D);
double fast_apply(const fast::Operator& F, const Vec& u, Vec& out, double a, double g, bool track);

// ---------------------------------------------------------------------------------------
// A march of the bar from rest, and what it returns.
struct Snapshot { double t; Vec sigma, v; };  // the bar at the level nearest a requested time [s], [Pa], [m/s]
struct Result {
  Vec x;                         // where the values belong [m]: the particles (riemann: its cells' centres)
  double dt = 0;                 // time step [s]
  std::size_t steps = 0;         // steps taken
  Vec t, sigma, sigma_exact, sigma_modal;  // at the probe, one entry per level n·dt (σ interpolated)
  std::vector<Snapshot> snapshots;
  double l1 = 0, l1_modal = 0;   // Σ|σ − σ_exact| / Σ|σ_exact| over the levels (modal: its own)
  double max_probe = 0;          // largest |σ| at the probe [Pa] (exact: |p0|)
  double max_bar = 0;            // largest |σ| anywhere on the bar [Pa] (exact: 2|p0|, fixed end)
  // The energy ledger (leapfrog and riemann; docs/findings-record.md, finding 9), per unit area [J/m²]:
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
Result run(const System& S, std::size_t steps, const std::function<void(std::size_t)>& on_level = {});
// The times t = T/2 + k·L/(2c), k = 0, 1, … (the pulse whole, at mid-bar or overlapping an end),
// each of which has its nearest level among the run's `steps`: the --field snapshots. (A time
// just past t_end whose nearest level is the last one is kept.)
inline Vec snapshot_times(const Config& cfg, std::size_t steps) {
  Vec times;
  const double dt = time_step(cfg), transit = cfg.L / wave_speed(cfg);
  for (double t = cfg.t_pulse / 2; std::llround(t / dt) <= (long long)steps; t += transit / 2) times.push_back(t);
  return times;
}
// floor(t_end/Δt) steps, for callers that have checked it is representable.
// A remedy's bound, said with 3 digits and rounded down, so that the value said holds (0.587 of a
// limit 0.5869 would still exceed it); within the checks' 1e-12 of a 3-digit value, that value.
inline double three_digits_below(double v) {
  const double scale = std::pow(10.0, 2 - std::floor(std::log10(v)));
  return std::floor(v * scale * (1 + 1e-12)) / scale;
}
inline std::size_t steps_to(const Config& cfg) { return std::size_t(std::floor(cfg.t_end / time_step(cfg) * (1 + 1e-12))); }
inline Result run(const Config& cfg) { return run(System(cfg), steps_to(cfg)); }

// What a run costs, said before it starts (the programs' work estimates; tests/test_estimates.cpp
// measures it against fig4_stress_wave over h, n, the layout and the method). W the neighbours of
// a row (ex::band_width; fd: 3). Measured on this project's machine:
//   the march, a particle-step: 1 ns where fast::Operator keeps one stencil (a uniform layout with
//     cspm, fd or sbp and W ≤ 11: its compiled widths; sbp2's rows differ at round-off), else
//     1 + 0.6 W ns (two operators, each coefficient read once), riemann 3 ns; viscosity 0.9 W ns
//     more (its pairs); and a level's own bookkeeping, 0.4 µs shared by the particles;
//   the build: 0.17 W µs a particle (the kernel sums of two operators and their fast forms:
//     0.6 µs at W = 5, 10 µs at W = 61 on a jittered layout), and sbp's or sbp2's
//     construction (methods::sbp_build_cost), whose band is still held when the march begins;
//   the memory: 100 B a particle (positions, norm, state, the ledger) and the operator's 8 B a
//     coefficient, held at once once on a uniform layout (the fast form keeps a stencil) or by fd, three
//     times off it (the first operator's fast form beside the second and its fast form being
//     made), four above width 15 (a fast form's rows, kept one by one, grow their arrays by
//     doubling); viscosity's pairs 12 B a coefficient.
struct Cost {
  double step_ns = 0;        // a particle-step, the level's bookkeeping included
  double build_seconds = 0;  // the operators, before the first step
  double bytes = 0;          // at the peak, the history and the snapshots aside
};
Cost run_cost(const Config& cfg);
// sbp's or sbp2's construction (methods::sbp_build_cost; in bar_methods.cpp, with the methods).
ex::BuildCost own_ends_build_cost(const Config& cfg);

// riemann's own march (bar_riemann.cpp): its one-pass steps, level(n, t, v, σ, between) after
// each (between: σ at the probe's two values, for a level inside one sweep of several steps),
// took(max |σ|, the step's energy change, the work of p) before the level that follows a step.
using Level = std::function<bool(std::size_t n, double t, const Vec& v, const Vec& sigma, const double* between)>;
using Took = std::function<void(double sigma_max, double energy_change, double work)>;
void march_riemann(const System& S, std::size_t steps, const std::vector<std::size_t>& snapshot_levels,
                   std::size_t probe, Vec& v, Vec& sigma, const Level& level, const Took& took);
Vec riemann_centres(const System& S);        // where riemann's values belong: its cells' centres
double riemann_smallest_cell(const System& S);  // its smallest inner cell, in mean spacings

// ---------------------------------------------------------------------------------------
// The stable time step (docs/stability.md; bar_stability.cpp). An explicit update is stable while
// Δt·λ lies in the integrator's region for every eigenvalue λ: on the imaginary axis up to
// |Δt·λ| ≤ 2 for symplectic Euler and leapfrog (λ = ±iω); forward Euler's region misses the axis.
// The linear right-hand side with zero boundary data on the state (v, σ) (2n unknowns), rows of
// the prescribed values (σ_1, v_N) zero: its eigenvalues are ±iω for a bounded scheme.
std::function<void(const Vec&, Vec&)> linear_rhs(const System& S);
// The largest c·Δt/Δx at which symplectic Euler and leapfrog stay bounded, 2c/(ω_max Δx), ω_max
// by power iteration (meaningful when the eigenvalues are imaginary); forward Euler has none: 0.
// safe_cfl is the same from the Gershgorin bound: never above the true limit, and cheap.
double stable_cfl(const System& S);
inline double stable_cfl(const Config& cfg) { return stable_cfl(System(cfg)); }
inline double safe_cfl(const System& S) {
  return S.cfg.integrator == sph::Integrator::euler ? 0 : 2 * S.c / (S.omega_bound * spacing(S.cfg));
}
// The largest n whose growth rate stability --map takes from every eigenvalue (growth.hpp).
constexpr std::size_t max_exact_n = 600;
// The likely reason a run grew, in words a user can act on.
std::string blowup_cause(const Config& cfg);

}  // namespace bar
