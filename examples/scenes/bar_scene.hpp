// bar_scene.hpp — the bar of Fig. 4 (examples/scenes/bar.hpp): its parameters (Config), the applied
// stress p(t), the two derivatives of Eq. 13 by method and ends, and the assembled system
// (System) that bar_run.hpp marches.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include "examples/support/fast.hpp"
#include "examples/operators/methods.hpp"
#include "examples/operators/riemann.hpp"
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

  // Builds both operators (bar.cpp, with the members below: compiled once).
  explicit System(const Config& cfg_);
  System(const System&) = delete;  // fields() refers to *this
  System& operator=(const System&) = delete;

  void viscous_pairs();  // the approaching pairs' coefficients (--viscosity > 0)
  // v += a ν v_,xx over the approaching pairs (from the v the kick starts with).
  void viscous_kick(double a, Vec& v) const;
  // Eq. 13 as sph::march takes it: p = v, q = σ; the kick v += a·σ_,x/ρ with σ(0) = p(t)
  // entering the mirrors, the drift σ += a·E v_,x; the end particles carry the data (Eq. 14–15).
  sph::TwoFields fields() const;
};


}  // namespace bar
