// advection.hpp — linear advection of a smooth pulse through [0, L]: a third scene, beyond the
// paper, built by docs/recipes.md "Add a scene" (one field, shaped like rod.hpp).
//
//   u_t + a u_x = 0,  x ∈ [0, L], a > 0;  u(x, 0) = 0;
//   inflow  at x = 0: u(0, t) = g(t), the pulse g(t) = A sin⁴(π t/T) for 0 ≤ t ≤ T, 0 after;
//   outflow at x = L: nothing is prescribed (the characteristics leave the domain there).
//   u_x from Eq. 10 (cspm), or another of methods::dx_names() (fd, sbp, sbp2).
//
// The scene only: its parameters (Config), its exact solution, the assembled system (System),
// its stable step and run(). Nothing here writes a file.
// Boundaries (Boundary): one_sided (default) — the operator's own rows at both ends, the inflow
// particle carries g(t); mirror — sph::assemble with both ends odd: about g(t) at the inflow and
// about the current end value u_N at the outflow, i.e. the ghosts continue u linearly (u_xx = 0
// there). Why one_sided is the default: while the pulse is inside the two agree, but the
// mirrors' linear continuation at the outflow assumes u_xx = 0, which the passing pulse breaks,
// and leaves more behind once it has gone (tests/test_advection.cpp compares them at t_end).
// sbp and sbp2 close their ends themselves (summation by parts on the real particles) and ignore the choice.
//
// Time update (Integrator): the eigenvalues λ of −a·D lie near the imaginary axis, and the
// outflow end damps (Re λ < 0). Forward Euler (sph::step's euler) misses the imaginary axis: it
// is bounded only for Δt < 2|Re λ|/|λ|², which the barely damped interior modes make tiny (at
// a·Δt/Δx = 0.02 it still grows within 30 transits). Richardson's leapfrog (sph::step's leapfrog) is stable on the imaginary
// segment |Δt λ| ≤ 1 only: a damped λ makes its parasitic root |z| > 1, so it grows within a few
// transits L/a at every Δt (try --integrator leapfrog --t-end 5). The core has nothing else for
// one field, so the default is the classical fourth-order Runge–Kutta method, written here on an
// sph::OneField: its region holds the imaginary axis up to |Δt λ| ≤ 2√2 and the left half-plane
// next to it, where the damped outflow modes lie; the limit 2√2/ρ(a D) is sharp to about 1 %.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "examples/operators/layout.hpp"
#include "examples/operators/spectral.hpp"
#include "examples/operators/by_name.hpp"
#include "sph.hpp"

namespace advection {

using sph::Vec;

enum class Boundary {
  one_sided,  // the operator's end rows; u_1 = g(t) (default)
  mirror      // mirror particles: odd about g(t) at x = 0, odd about u_N at x = L (linear continuation)
};
enum class Integrator {
  rk4,       // classical Runge–Kutta, 4th order: imaginary axis up to |Δt λ| ≤ 2√2 (default)
  leapfrog,  // sph::step's Richardson two-step scheme: |Δt λ| ≤ 1 on the imaginary axis only
  euler      // sph::step's forward Euler: grows on a near-imaginary spectrum (shown, not used)
};

struct Config {
  // The scene (SI units; u in units of its own).
  double a = 1;       // advection speed [m/s], > 0 (inflow at x = 0)
  double L = 1;       // length of the domain [m]
  double A = 1;       // height of the pulse [u]
  double T = 0.5;     // duration of the pulse g(t) at the inflow [s] (a length a·T = L/2)
  // The discretisation.
  std::size_t n = 101;              // particles on [0, L], both ends included
  methods::Layout layout;           // where they sit (uniform)
  double h_ratio = 1.5;             // smoothing length h/Δx, Δx the mean spacing
  sph::Kernel kernel = sph::cubic;  // Eq. 4
  std::string method = "cspm";      // u_x: Eq. 10, or another of methods::dx_names()
  Integrator integrator = Integrator::rk4;
  Boundary boundary = Boundary::one_sided;
  double cfl = 0.5;                 // a·Δt/Δx
  double t_end = 1.5;               // last output time [s] (the pulse has just left: L/a + T)
  int profiles = 6;                 // output times t_end·k/profiles, k = 1..profiles
  double blowup = 10;               // stop when |u| > blowup·A or u is not finite
};

inline double spacing(const Config& cfg) { return cfg.L / double(cfg.n - 1); }  // mean Δx
inline double time_step(const Config& cfg) { return cfg.cfl * spacing(cfg) / cfg.a; }
inline Vec output_times(const Config& cfg) {
  Vec t;
  for (int k = 1; k <= cfg.profiles; ++k) t.push_back(cfg.t_end * k / cfg.profiles);
  return t;
}

// ---------------------------------------------------------------------------------------
// The inflow data and the exact solution. g = A sin⁴(πt/T) on [0, T] is C³ (its first three
// derivatives vanish at 0 and T), smooth enough for a second-order scheme to show its order.
// u is constant along the characteristics x − a t = const, and the one through (x, t) entered
// at x = 0 at time t − x/a, when u was g(t − x/a); before that (t < x/a) it started at t = 0
// from u(x, 0) = 0. Both are g(t − x/a) with g = 0 for negative times:
//   u(x, t) = g(t − x/a),   u_t = g',  u_x = −g'/a,  so u_t + a u_x = 0.
inline double g(const Config& cfg, double t) {
  if (t <= 0 || t >= cfg.T) return 0;
  const double s = std::sin(3.14159265358979323846 * t / cfg.T);
  return cfg.A * s * s * s * s;
}
inline double g_dot(const Config& cfg, double t) {  // dg/dt: the inflow particle's rate
  if (t <= 0 || t >= cfg.T) return 0;
  const double w = 3.14159265358979323846 / cfg.T, s = std::sin(w * t);
  return 4 * cfg.A * w * s * s * s * std::cos(w * t);
}
inline double u_exact(const Config& cfg, double x, double t) { return g(cfg, t - x / cfg.a); }

// ---------------------------------------------------------------------------------------
// u_x on the scene's particles with the chosen ends (see the banner).
inline sph::Operator derivative(const Config& cfg, const Vec& x) {
  const sph::Builder D = methods::dx_builder(cfg.method);
  const double h = cfg.h_ratio * sph::mean_spacing(x);
  if (cfg.boundary == Boundary::one_sided || methods::own_ends(cfg.method)) return D(sph::Particles(x, h, cfg.kernel));
  return methods::with_mirrors(cfg.method, D, x, h, cfg.kernel, sph::Reflect::odd, sph::Reflect::odd);
}

// The assembled semi-discrete system u̇ = −a D u, built once (the particles do not move).
class System {
 public:
  Config cfg;
  Vec x;            // particle positions [m]
  sph::Operator M;  // −a·D: the whole per-step work

  explicit System(const Config& cfg_) : cfg(cfg_), x(cfg_.layout.on(0, cfg_.L, cfg_.n)) {
    M = derivative(cfg, x);
    M.scale(-cfg.a);
  }
  System(const System&) = delete;  // field() refers to *this
  System& operator=(const System&) = delete;

  // u̇ = −a u_x at every particle, the mirrors reading g(t) and u_N; the inflow particle follows
  // the data, u̇_1 = g'(t) (so that every Runge–Kutta stage sees the right inflow value).
  void rate(double t, const Vec& u, Vec& u_dot) const {
    M.apply(u, u_dot, g(cfg, t), u.back());
    u_dot[0] = g_dot(cfg, t);
  }
  void fix(double t, Vec& u) const { u[0] = g(cfg, t); }  // the prescribed inflow value
  sph::OneField field() const {
    sph::OneField F;
    F.F = [this](double t, const Vec& u, Vec& u_dot) { rate(t, u, u_dot); };
    F.fix = [this](double t, Vec& u) { fix(t, u); };
    return F;
  }
};

// One classical Runge–Kutta step of u̇ = F(t, u), then F.fix at t + Δt; k holds the scratch.
inline void rk4(const sph::OneField& F, double t, double dt, Vec& u, Vec (&k)[5]) {
  const std::size_t N = u.size();
  for (Vec& v : k) v.resize(N);
  Vec& w = k[4];
  F.F(t, u, k[0]);
  for (std::size_t I = 0; I < N; ++I) w[I] = u[I] + 0.5 * dt * k[0][I];
  F.F(t + 0.5 * dt, w, k[1]);
  for (std::size_t I = 0; I < N; ++I) w[I] = u[I] + 0.5 * dt * k[1][I];
  F.F(t + 0.5 * dt, w, k[2]);
  for (std::size_t I = 0; I < N; ++I) w[I] = u[I] + dt * k[2][I];
  F.F(t + dt, w, k[3]);
  for (std::size_t I = 0; I < N; ++I) u[I] += dt / 6 * (k[0][I] + 2 * k[1][I] + 2 * k[2][I] + k[3][I]);
  F.fix(t + dt, u);
}

// ---------------------------------------------------------------------------------------
// Stability. The linear right-hand side with zero data (u_1 carries no unknown): its spectral
// radius ρ of −a D by power iteration, and the largest a·Δt/Δx with Δt·ρ inside the chosen
// integrator's interval on the imaginary axis (2√2 for rk4, 1 for leapfrog, none for euler).
inline std::function<void(const Vec&, Vec&)> linear_rhs(const System& S) {
  return [&S](const Vec& in, Vec& out) {
    thread_local Vec u;
    u = in;
    u[0] = 0;
    S.M.apply(u, out, 0, u.back());
    out[0] = 0;
  };
}
inline double axis_limit(Integrator i) { return i == Integrator::rk4 ? 2 * std::sqrt(2.0) : i == Integrator::leapfrog ? 1 : 0; }
inline double stable_cfl(const System& S) {
  return axis_limit(S.cfg.integrator) * S.cfg.a / (methods::spectral_radius(linear_rhs(S), S.cfg.n) * spacing(S.cfg));
}
inline double stable_cfl(const Config& cfg) { return stable_cfl(System(cfg)); }

// The likely reason a run grew, in words a user can act on.
inline std::string blowup_cause(const Config& cfg) {
  if (cfg.integrator == Integrator::euler)
    return "forward Euler grows on a near-imaginary spectrum (advection) at any practical dt; use --integrator rk4";
  const double limit = stable_cfl(cfg);
  if (cfg.cfl > 0.99 * limit)
    return "dt at or above the stability limit a*dt/dx <= " + std::to_string(limit) + " (dt*rho(a*D) on the imaginary "
           "axis); lower --cfl";
  if (cfg.integrator == Integrator::leapfrog)
    return "leapfrog is stable on the imaginary axis only: the damped outflow modes (Re lambda < 0) grow its "
           "parasitic mode; use --integrator rk4";
  if (!cfg.layout.uniform() && !methods::own_ends(cfg.method))
    return "on an irregular layout (" + cfg.layout.describe() + ") method " + cfg.method +
           " loses summation by parts: eigenvalues with positive real part; use --method sbp";
  return "growth with rk4 below its limit: eigenvalues of -a*D with positive real part";
}

// ---------------------------------------------------------------------------------------
struct Profile {
  double t;          // output time [s], hit exactly
  Vec u, u_exact;    // at every particle
  double max_error;  // max_I |u_I − u_exact(x_I, t)|
};
struct Result {
  Vec x;                          // particle positions [m]
  double dt = 0;                  // the time step (the last one before an output time may be shorter) [s]
  std::size_t steps = 0;          // steps taken
  std::vector<Profile> profiles;  // one per output time reached
  bool blew_up = false;           // the run stopped at the first sign of growth
  std::size_t blowup_step = 0;    // the step after which |u| > blowup·A or u is not finite
  double blowup_time = 0;         // its time [s]
};

// Marches from u = 0 through output_times(cfg), shortening the last step before each output
// time to land on it (which restarts leapfrog's two-step scheme with an Euler step); stops at
// the first sign of growth.
inline Result run(const Config& cfg) {
  const System S(cfg);
  const sph::OneField F = S.field();
  Result R;
  R.x = S.x;
  R.dt = time_step(cfg);
  Vec u(cfg.n, 0), u_prev, k[5];
  double t = 0;
  const double limit = cfg.blowup * std::abs(cfg.A);
  for (double t_out : output_times(cfg)) {
    while (t < t_out) {
      double dt = R.dt;
      const bool last = t_out - t <= dt * (1 + 1e-9);
      if (last && (dt = t_out - t) != R.dt) u_prev.clear();
      if (cfg.integrator == Integrator::rk4) rk4(F, t, dt, u, k);
      else sph::step(cfg.integrator == Integrator::euler ? sph::Integrator::euler : sph::Integrator::leapfrog, F, t, dt, u, u_prev);
      t = last ? t_out : t + dt;
      ++R.steps;
      bool grown = false;
      for (double v : u) grown |= !(std::abs(v) <= limit);  // nan counts as grown
      if (grown) {
        R.blew_up = true;
        R.blowup_step = R.steps;
        R.blowup_time = t;
        return R;
      }
    }
    Profile P{t, u, Vec(cfg.n), 0};
    for (std::size_t I = 0; I < cfg.n; ++I) {
      P.u_exact[I] = u_exact(cfg, S.x[I], t);
      P.max_error = std::max(P.max_error, std::abs(u[I] - P.u_exact[I]));
    }
    R.profiles.push_back(std::move(P));
  }
  return R;
}

}  // namespace advection
