// TODO begin banner: replace this block (step 8) with the program's own banner: the problem and
// its equations, what to look at, and the lines below.
// scene — the starter program of docs/recipes.md "Add a scene" (step 8), around scene.hpp: a
// string u_tt + γ u_t = c² u_xx fixed at both ends. Copy it to examples/studies/NAME.cpp, change
// `program` below, the include of "examples/scenes/scene.hpp" and `scene::` to your names, and
// fill the TODOs; the Makefile builds every examples/studies/*.cpp as examples/NAME.
// TODO end
//
// What to look at: TODO (what the run shows, and which flag to try).
//
// Build and run:   make && ./examples/NAME
// Writes CSV:      x,u,u_exact   (one row per particle, at t_end)
#include <cmath>
#include <cstdio>
#include <string>

#include "examples/operators/by_name.hpp"
#include "examples/scenes/scene.hpp"
#include "examples/support/band_width.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/estimate.hpp"
#include "examples/support/output.hpp"
#include "sph.hpp"

namespace {

const char* const program = "scene";  // the program's name in every message and file name

// 1. Parameters: a flag per Config field a user sets (all but blowup), units in the help; est:
//    --kernel and the layout.
struct Options {
  scene::Config cfg;
  long n = long(cfg.n);
  std::string weight = "absgrad", boundary = "mirror", integrator = "leapfrog";
  std::string output = std::string("out/") + program + ".csv";
  ex::EstimateFlags est;
};
ex::Cli command_line(Options& o) {
  scene::Config& cfg = o.cfg;
  ex::Cli cli(program, "A string u_tt + gamma u_t = c^2 u_xx fixed at both ends, against its exact solution.\nUsage: " +
                           std::string(program) + " [options]");
  cli.real("--c", cfg.c, 0, 1e9, "wave speed [m/s]", true);
  cli.real("--L", cfg.L, 0, 1e9, "length [m]", true);
  cli.real("--A", cfg.A, 0, 1e9, "amplitude of the initial shape [m]", true);
  cli.real("--gamma", cfg.gamma, 0, 1e9, "damping rate [1/s] (0: none)");
  cli.integer("--n", o.n, 3, 10000000, "particles on [0, L], both ends included");
  cli.real("--h-ratio", cfg.h_ratio, 0.5, 10, "smoothing length h / dx", true);
  cli.choice("--method", cfg.method, methods::dxx_names(), "u_xx: cspm = Eq. 12, fd = three-point, sbp/sbp2 = D twice");
  cli.choice("--weight", o.weight, {"absgrad", "kernel"}, "Eq. 12's symmetric weight: |dw/dx| (the paper's) or w");
  cli.choice("--boundary", o.boundary, {"mirror", "one-sided"},
             "ends: mirror particles (u odd) or one-sided rows (fd always mirrors; sbp and sbp2 close their own ends)");
  cli.choice("--integrator", o.integrator, {"symplectic", "leapfrog"}, "time update (both bounded on a wave)");
  cli.real("--cfl", cfg.cfl, 0, 100, "c * dt / dx", true);
  cli.real("--t-end", cfg.t_end, 0, 1e6, "last time [s]", true);
  o.est.add(cli);
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  return cli;
}
void configure(Options& o, const ex::Cli& cli) {
  o.cfg.n = std::size_t(o.n);
  o.cfg.weight = o.weight == "kernel" ? sph::Weight::kernel : sph::Weight::absgrad;
  o.cfg.boundary = o.boundary == "mirror" ? scene::Boundary::mirror : scene::Boundary::one_sided;
  o.cfg.integrator = o.integrator == "symplectic" ? sph::Integrator::symplectic : sph::Integrator::leapfrog;
  o.cfg.kernel = o.est.K();
  o.cfg.layout = o.est.layout(cli);
}

// 2. The work estimated: one pass over the band of neighbours a step (estimate.hpp's Work: the
//    particle-steps at ~10 ns each give the time it announces, then the CSV's rows and columns,
//    the memory held; check() refuses what cannot fit and announces a long run).
void estimate(const scene::Config& cfg, const std::string& output) {
  const std::size_t steps = ex::step_count(cfg.t_end, scene::time_step(cfg), "--t-end / --cfl");
  const double N = double(cfg.n), W = double(ex::band_width(cfg.layout, cfg.n, cfg.h_ratio, cfg.kernel));
  const double cost = N * double(steps) * W / 5;  // a band of W neighbours costs about W/5 particle-steps
  ex::Work(cost, N, 3, ex::operator_bytes(N, W) * 3 + N * 8 * 6).no_progress_flag().check(program, output);
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run(program, [&] {
    // 1. Parameters.
    Options o;
    ex::Cli cli = command_line(o);
    cli.parse(argc, argv);
    configure(o, cli);
    const scene::Config& cfg = o.cfg;

    // 2. The output, opened before any computing (a path that cannot be written fails now), and
    //    the work estimated.
    ex::Output out(o.output);
    estimate(cfg, o.output);

    // 3. Run; warn above the predicted limit, stop with status 3 on growth.
    const double limit = scene::stable_cfl(scene::System(cfg));
    if (cfg.cfl > limit)
      std::fprintf(stderr, "%s: warning: --cfl %g exceeds the predicted limit %.4g; expect growth\n", program, cfg.cfl, limit);
    const scene::Result R = scene::run(cfg);
    if (R.blew_up) {
      std::fprintf(stderr, "%s: the solution grew without bound at step %zu (t = %.4g s).\nLikely cause: %s\n", program,
                   R.blowup_step, R.blowup_time, scene::blowup_cause(cfg).c_str());
      throw ex::Exit{3};
    }

    // 4. Write, then the summary: how far from the exact solution.
    out.line("x,u,u_exact");
    const double t = double(R.steps) * scene::time_step(cfg);
    for (std::size_t I = 0; I < cfg.n; ++I) out.row({R.x[I], R.u[I], scene::u_exact(cfg, R.x[I], t)});
    const std::string path = out.commit();
    std::fprintf(out.report(), "%s: %zu particles, h = %g dx, method %s, c*dt/dx = %g (stable below %.4g), %zu steps to "
                 "t = %g s; max |u - u_exact| = %.4g\n", program, cfg.n, cfg.h_ratio, cfg.method.c_str(), cfg.cfl, limit,
                 R.steps, t, R.max_error);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
