// TODO begin banner: replace this block (step 1) with the scene's own banner: its equations,
// boundary conditions, what lives in the file, the boundary treatments and why the default.
// scene.hpp — the starter of docs/recipes.md "Add a scene", for a problem second order in time,
//   u_tt + γ u_t = c² u_xx on [0, L],  u = 0 at x = 0 and x = L,  u(x, 0) = u0(x),  u_t(x, 0) = 0
// (a string fixed at both ends, damped when γ > 0), written as the two fields sph::march takes,
// p = u_t, q = u:
//   kick   p_t = c² D2 q − γ p   (D2 the second derivative with the ends closed; see fields()),
//   drift  q += a·p.
// Copy it to examples/scenes/NAME.hpp, rename the namespace, and fill each TODO (the recipe's step is
// named at each; replace what lies between "TODO begin" and "TODO end"). As it is it compiles
// and runs, and does nothing: u0, u_exact and D2 are zero.
// (A first-order form, two fields v = u_t and ε = u_x with Eq. 10 twice, is the bar's shape:
// examples/scenes/bar.hpp.) The worked answer of a one-field scene is examples/scenes/advection.hpp.
// TODO end
#pragma once
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "examples/operators/layout.hpp"
#include "examples/operators/spectral.hpp"
#include "examples/operators/by_name.hpp"
#include "sph.hpp"

namespace scene {

using sph::Vec;

// Step 2. The choices, one line of meaning per value. TODO: say why the default is the default.
enum class Boundary {
  mirror,    // mirror particles: u odd about 0 at both ends (the reflection that keeps u = 0)
  one_sided  // the operator's own rows near the ends, the end values imposed
};

// Step 3. The parameters: the problem in SI units, then the discretisation.
struct Config {
  double c = 1;       // wave speed [m/s]
  double L = 1;       // length [m]
  double A = 1e-2;    // amplitude of the initial shape [m]
  double gamma = 0;   // damping rate [1/s] (u_tt + γ u_t = c² u_xx; 0: the plain string)
  std::size_t n = 101;                 // particles on [0, L], both ends included
  methods::Layout layout;              // uniform unless told otherwise
  double h_ratio = 1.5;                // h / mean spacing
  sph::Kernel kernel = sph::cubic;
  std::string method = "cspm";         // one of methods::dxx_names()
  sph::Weight weight = sph::Weight::absgrad;  // Eq. 12's S
  Boundary boundary = Boundary::mirror;
  // Leapfrog: bounded on an imaginary spectrum, which a fixed string has (λ = ±iω, ω² the
  // eigenvalues of −c² D2). Stable while Δt·ω_max < 2, ω_max = √ρ(c² D2): the square root,
  // because the equation is second order in time (a first-order scene takes ρ itself).
  sph::Integrator integrator = sph::Integrator::leapfrog;
  double cfl = 0.5;     // c·Δt/Δx
  double t_end = 2;     // [s] (one period of the fundamental is 2L/c)
  double blowup = 10;   // |u| > blowup·A (or not finite) stops the run
};
inline double spacing(const Config& cfg) { return cfg.L / double(cfg.n - 1); }  // mean Δx
inline double time_step(const Config& cfg) { return cfg.cfl * spacing(cfg) / cfg.c; }

// Step 4. The initial shape and the exact solution, with its derivation in a comment.
inline double u0(const Config& cfg, double x) {
  // TODO begin u0: a shape with u0(0) = u0(L) = 0 (a sine mode, or a plucked triangle)
  (void)cfg, (void)x;
  return 0;
  // TODO end
}
inline double u_exact(const Config& cfg, double x, double t) {
  // TODO begin u_exact: d'Alembert's two travelling halves of the odd 2L-periodic u0, or its Fourier
  // series; with damping each sine mode of frequency ω decays as e^{−γt/2} (cos ω_d t + γ/(2ω_d) sin ω_d t),
  // ω_d² = ω² − γ²/4
  (void)t;
  return u0(cfg, x);
  // TODO end
}

// Step 5. The assembled system, built once.
inline sph::Operator second_derivative(const Config& cfg, const Vec& x) {
  const double h = cfg.h_ratio * sph::mean_spacing(x);
  // TODO begin D2: the second derivative with the ends closed
  //   mirrors:   methods::with_mirrors(cfg.method, methods::dxx_builder(cfg.method, cfg.weight), x, h,
  //                                    cfg.kernel, sph::Reflect::odd, sph::Reflect::odd)
  //   one-sided: methods::dxx_builder(cfg.method, cfg.weight)(sph::Particles(x, h, cfg.kernel))
  //   sbp, sbp2: methods::sbp_dxx(sph::Particles(x, h, cfg.kernel), false, cfg.method == "sbp2" ? 2 : 1)
  (void)h;
  return sph::Operator(std::vector<std::size_t>(x.size(), 0), 1);  // a placeholder: all zero
  // TODO end
}

class System {
 public:
  Config cfg;
  Vec x;            // particle positions [m]
  sph::Operator K;  // c²·D2: the whole per-step work
  double dt;        // time step [s]

  explicit System(const Config& cfg_)
      : cfg(cfg_), x(cfg_.layout.on(0, cfg_.L, cfg_.n)), K(second_derivative(cfg_, x)), dt(time_step(cfg_)) {
    K.scale(cfg.c * cfg.c);
  }
  System(const System&) = delete;  // fields() refers to *this
  System& operator=(const System&) = delete;

  sph::TwoFields fields() const {
    sph::TwoFields F;
    // The kick solves p_t = c² D2 q − γ p over its length a with q frozen, exactly:
    //   p ← e^{−γa} p + (1 − e^{−γa})/γ · c² D2 q   (γ = 0: p += a·c² D2 q).
    // A term in the kicked field itself (the damping −γ p) must be solved, not added: two half
    // kicks done so are one whole kick (sph::march merges them), so the march stays second order
    // in time for any γ and the damping never limits the step. p += a (c² D2 q − γ p) would be
    // first order in γ (march's merged kick reads p half a step late) and unstable for γ·a > 2.
    F.kick = [this](double, const Vec& q, double a, Vec& p) {
      const double decay = std::exp(-cfg.gamma * a), reach = cfg.gamma > 0 ? -std::expm1(-cfg.gamma * a) / cfg.gamma : a;
      if (cfg.gamma > 0)
        for (double& v : p) v *= decay;
      K.apply_add(q, p, reach, 0, 0);  // data: u = 0
    };
    F.drift = [](double, const Vec& p, double a, Vec& q) {
      for (std::size_t I = 0; I < q.size(); ++I) q[I] += a * p[I];
    };
    F.fix_p = [](double, Vec& p) { p.front() = p.back() = 0; };  // the ends do not move
    F.fix_q = [](double, Vec& q) { q.front() = q.back() = 0; };
    return F;
  }
};

// Step 6. The stable step: ρ(c² D2) by power iteration on the map q → c² D2 q with the end
// rows zero (they are prescribed), and Δt·√ρ < 2 for leapfrog. (Not the bar's linear_rhs: that
// one is for its fast operators and 2n unknowns.)
inline double stable_cfl(const System& S) {
  const auto A = [&S](const Vec& in, Vec& out) {
    Vec q = in;
    q.front() = q.back() = 0;
    S.K.apply(q, out, 0, 0);
    out.front() = out.back() = 0;
  };
  const double rho = methods::spectral_radius(A, S.x.size());
  return rho > 0 ? 2 / std::sqrt(rho) * S.cfg.c / spacing(S.cfg) : INFINITY;  // c·Δt/Δx
}
inline std::string blowup_cause(const Config& cfg) {
  // TODO begin blowup_cause: say which flag to change, in words
  return "--cfl above the limit " + std::to_string(stable_cfl(System(cfg))) + "?";
  // TODO end
}

// Step 7. The march, its checks and its distance from the exact solution. Writes no file.
struct Result {
  Vec x;                       // particle positions [m]
  std::size_t steps = 0;       // levels reached
  double max_error = 0;        // max over every level and particle of |u − u_exact|
  Vec u;                       // u at the last level
  bool blew_up = false;
  std::size_t blowup_step = 0;
  double blowup_time = 0;      // [s]
};
inline Result run(const Config& cfg) {
  const System S(cfg);
  Result R;
  R.x = S.x;
  Vec p(cfg.n, 0), q(cfg.n);
  for (std::size_t I = 0; I < cfg.n; ++I) q[I] = u0(cfg, S.x[I]);
  const std::size_t steps = std::size_t(std::floor(cfg.t_end / S.dt * (1 + 1e-12)));
  const double limit = cfg.blowup * std::abs(cfg.A);
  const auto level = [&](std::size_t n, double t, const Vec&, const Vec& u) {
    for (std::size_t I = 0; I < cfg.n; ++I) {
      if (!(std::abs(u[I]) <= limit)) {  // nan counts as grown
        R.blew_up = true;
        R.blowup_step = n;
        R.blowup_time = t;
        return false;
      }
      R.max_error = std::max(R.max_error, std::abs(u[I] - u_exact(cfg, S.x[I], t)));
    }
    R.steps = n;
    return true;
  };
  sph::march(cfg.integrator, S.fields(), 0, S.dt, steps, p, q, level);
  R.u = q;
  return R;
}

}  // namespace scene
