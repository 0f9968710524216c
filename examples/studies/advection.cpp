// advection — a scene beyond the paper: a smooth pulse carried through [0, L] at speed a,
//   u_t + a u_x = 0,  u(x, 0) = 0,  u(0, t) = g(t) = A sin⁴(π t/T) for t ≤ T (then 0), outflow at x = L,
// with u_x from Eq. 10 (--method cspm), three-point differences (fd) or the summation-by-parts
// operator (sbp), against the exact solution u(x, t) = g(t − x/a). The scene itself (exact
// solution, the assembled system, the Runge–Kutta step, the stability limit) is
// examples/scenes/advection.hpp; it was built by docs/recipes.md "Add a scene" as a model to copy.
//
// What to look at: the pulse enters at x = 0, crosses the domain in L/a = 1 s and leaves through
// x = L by t = L/a + T = 1.5 s. Inside, every method is second order (halve the spacing: the
// error falls about four times, tests/test_advection.cpp); CSPM, whose kernel smooths over
// 2h = 3 dx, carries a dispersive wake behind the pulse, more than fd does at the same n. At the
// last output time the exact solution is zero: what is left is the wake and what the outflow
// end reflected. --boundary mirror (ghosts that continue u linearly) leaves more behind there
// once the wake itself is small (--n 401).
// Time update (examples/scenes/advection.hpp says why): classical Runge–Kutta (rk4) by default,
// stable up to a·Δt/Δx = 2√2/(ρ(a·D) Δx/a); with --integrator leapfrog --t-end 5 the damped
// outflow modes grow Richardson's parasitic mode and the run stops with exit status 3, and so
// does --integrator euler or a --cfl above the limit (both warned about before the run).
//
// Build and run:   make && ./examples/advection
// Sample runs:     ./examples/advection --n 201 --method fd -o out/advection_fd.csv
//                  ./examples/advection --jitter 0.3 --seed 2 --method sbp -o -
//                  ./examples/advection --integrator leapfrog --t-end 5     (stops: exit status 3)
// Writes CSV:      t,x,u,u_exact   (one row per output time t = k·t_end/6, k = 1..6, and particle)
#include <cmath>
#include <cstdio>
#include <string>

#include "examples/scenes/advection.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "examples/support/band_width.hpp"
#include "examples/support/estimate.hpp"
#include "sph.hpp"
#include "examples/operators/by_name.hpp"

namespace {

struct Options {
  advection::Config cfg;  // the scene's a, L and pulse, and what the flags set
  std::string boundary = "one-sided", integrator = "rk4", output = "out/advection.csv";  // as the flags name them
};

Options parse(int argc, char** argv) {
  Options o;
  advection::Config& cfg = o.cfg;
  long n = long(cfg.n);  // the flags set the rest of cfg directly
  ex::Cli cli("advection",
              "Linear advection u_t + a u_x = 0 of a smooth inflow pulse (u_x by Eq. 10, fd or sbp),\n"
              "against the exact solution u = g(t - x/a).\n"
              "Usage: advection [options]");
  cli.integer("--n", n, 3, 10000000, "particles on [0, L], both ends included");
  cli.real("--h-ratio", cfg.h_ratio, 0.5, 10, "smoothing length h / dx, dx = L / (n - 1)", true);
  cli.choice("--method", cfg.method, methods::dx_names(),
             "u_x: cspm = Eq. 10, fd = three-point differences, sbp = summation-by-parts operator, sbp2 = the same "
             "exact for quadratics (needs --h-ratio 2.5 or so)");
  cli.choice("--boundary", o.boundary, {"one-sided", "mirror"},
             "ends: the operator's own rows, or mirror particles continuing u linearly (not for fd, sbp, sbp2)");
  cli.choice("--integrator", o.integrator, {"rk4", "leapfrog", "euler"},
             "time update: classical Runge-Kutta, Richardson's leapfrog, forward Euler");
  cli.real("--cfl", cfg.cfl, 0, 100, "a * dt / dx", true);
  cli.real("--t-end", cfg.t_end, 0, 1e6, "last output time [s]; the profiles are written at t_end * k / 6, k = 1..6", true);
  ex::EstimateFlags est;
  est.add(cli);
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  cli.parse(argc, argv);
  if (cfg.method == "fd")
    ex::refuse_unread(cli, argc, argv, cfg.method, {"--h-ratio", "--kernel", "--boundary"},
                      "three-point differences of the nearest neighbours, one-sided at the ends: no kernel");
  if (cfg.method == "sbp" || cfg.method == "sbp2")
    ex::refuse_unread(cli, argc, argv, cfg.method, {"--boundary"}, "its ends are its own, built into the operator");
  cfg.n = std::size_t(n);
  cfg.boundary = o.boundary == "mirror" ? advection::Boundary::mirror : advection::Boundary::one_sided;
  cfg.integrator = o.integrator == "euler"      ? advection::Integrator::euler
                   : o.integrator == "leapfrog" ? advection::Integrator::leapfrog
                                                : advection::Integrator::rk4;
  cfg.kernel = est.K();
  cfg.layout = est.layout(cli);
  return o;
}

// The work, estimated first: rk4 evaluates the rate four times a step, each a pass over the
// band of neighbours (about 2·support·h/Δx + 1 of them); sbp's and sbp2's construction before
// the first step (methods::sbp_build_cost: it grows as (h/Δx)³ a particle).
void estimate_work(const advection::Config& cfg, const std::string& output) {
  const double dt = advection::time_step(cfg);
  const std::size_t steps = ex::step_count(cfg.t_end, dt, "--t-end / --cfl") + std::size_t(cfg.profiles);
  const double N = double(cfg.n), W = double(ex::band_width(cfg.layout, cfg.n, cfg.h_ratio, cfg.kernel));
  const double rates = cfg.integrator == advection::Integrator::rk4 ? 4 : 1;  // rate evaluations a step
  const double cost = N * double(steps) * rates * W / 5;
  ex::BuildCost build;
  if (methods::own_ends(cfg.method))
    build = methods::sbp_build_cost(cfg.layout, cfg.n, cfg.h_ratio, cfg.kernel, cfg.method == "sbp2" ? 2 : 1);
  // memory: the operators being built (or sbp's construction); the state; the profiles
  const double memory = std::max(ex::operator_bytes(N, W) * 3, build.bytes) + N * 8 * (8 + 2.0 * cfg.profiles);
  ex::Work(cost, N * cfg.profiles, 4, memory).no_progress_flag()
      .plus(build.seconds, "building the " + cfg.method + " operator").check("advection", output);
}

// A warning when the step is above the predicted limit (rk4, leapfrog) or the integrator cannot
// be stable at all (euler).
void warn_if_unstable(const Options& o) {
  if (o.cfg.integrator == advection::Integrator::euler) {
    std::fprintf(stderr, "advection: warning: forward Euler grows on a near-imaginary spectrum at any practical dt; "
                         "expect growth (use --integrator rk4)\n");
  } else if (const double limit = advection::stable_cfl(o.cfg); o.cfg.cfl > limit) {
    std::fprintf(stderr, "advection: warning: --cfl %g exceeds the predicted stability limit a*dt/dx = %.4g of %s; "
                         "expect growth\n", o.cfg.cfl, limit, o.integrator.c_str());
  }
}

// A run that grew stops the program: why, and exit status 3.
void stop_if_grew(const advection::Config& cfg, const advection::Result& R) {
  if (!R.blew_up) return;
  std::fprintf(stderr, "advection: the solution grew without bound at step %zu (t = %.4g s): |u| above %g or not "
                       "finite.\nLikely cause: %s\n", R.blowup_step, R.blowup_time, cfg.blowup * std::abs(cfg.A),
               advection::blowup_cause(cfg).c_str());
  throw ex::Exit{3};
}

// The run's parameters, and each profile's largest error against the exact solution.
void print_summary(std::FILE* r, const Options& o, const advection::Result& R) {
  const advection::Config& cfg = o.cfg;
  std::fprintf(r, "advection: a = %g m/s on [0, %g] m, pulse A sin^4(pi t/T) at x = 0 with A = %g, T = %g s; "
               "%zu particles (%s), h = %g dx, %s kernel, method %s, %s ends, %s, a*dt/dx = %g (dt = %.4g s), %zu steps\n",
               cfg.a, cfg.L, cfg.A, cfg.T, cfg.n, cfg.layout.describe().c_str(), cfg.h_ratio, cfg.kernel.name,
               cfg.method.c_str(), methods::own_ends(cfg.method) ? "summation-by-parts" : o.boundary.c_str(),
               o.integrator.c_str(), cfg.cfl, R.dt, R.steps);
  std::fprintf(r, "  %10s  %14s  %12s\n", "t [s]", "max|u - exact|", "max|exact|");
  for (const advection::Profile& P : R.profiles) {
    double scale = 0;
    for (double v : P.u_exact) scale = std::max(scale, std::abs(v));
    std::fprintf(r, "  %10.4g  %14.4g  %12.4g\n", P.t, P.max_error, scale);
  }
  std::fprintf(r, "  largest error at the end (t = %g s): %.4g\n", R.profiles.back().t, R.profiles.back().max_error);
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("advection", [&] {
    // 1. Parameters (the scene's a, L and pulse are in advection::Config).
    const Options o = parse(argc, argv);

    // 2. The output, opened now (a path that cannot be written fails before the work), and the work.
    ex::Output out(o.output);
    estimate_work(o.cfg, o.output);

    // 3. Run, warned first when it is expected to grow.
    warn_if_unstable(o);
    const advection::Result R = advection::run(o.cfg);
    stop_if_grew(o.cfg, R);

    // 4. Write the profiles.
    out.line("t,x,u,u_exact");
    for (const advection::Profile& P : R.profiles)
      for (std::size_t I = 0; I < o.cfg.n; ++I) out.row({P.t, R.x[I], P.u[I], P.u_exact[I]});
    const std::string path = out.commit();

    // 5. Summary.
    print_summary(out.report(), o, R);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
