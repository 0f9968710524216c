// fig5_heat — Fig. 5 of the paper: heat conduction in a rod of length L = 0.1, κ = k/(ρc) = 1,
// initially at T = 0. Fig. 5a (--case both-hot): both ends held at T = 1 (Eq. 16). Fig. 5b
// (--case insulated): T(0) = 1, the end x = L insulated, T_,x = 0 (Eq. 17). T_,xx from Eq. 12;
// the profiles at several times against the Fourier series of the exact solution. The scene
// itself (exact solution, the assembled system) is examples/scenes/rod.hpp.
//
// What to look at: the heat enters from the hot end(s) as an erfc-shaped front; with both
// ends hot the rod tends to T = 1 on the time scale L²/(π²κ) ≈ 1 ms; with one end insulated
// four times slower (4L²/(π²κ) ≈ 4 ms), the insulated end lagging. The largest error is at the
// first output time, where the front is steepest. --boundary paper converges at order 2 with
// both ends hot but only at order 1 when insulated (see tests/test_rod.cpp).
// Δt is --dt-factor times the largest stable forward-Euler step 2/ρ(κ·D2), ρ the spectral
// radius of the assembled operator; --dt-factor above 1 and --integrator leapfrog (Richardson's
// scheme, unstable for diffusion at any Δt) grow without bound and stop with exit status 3;
// both are warned about on standard error before the run (examples/stability checks the limit).
// The steps are counted before the run (examples/support/estimate.hpp): a count beyond ex::max_steps
// (--times 1e6 with --dt-factor 1e-3, --dt-factor 1e-9) is refused with status 2, a run estimated
// above 10 s is announced; --progress shows how far it has got. --times may repeat a time and
// need not be sorted: each distinct time is written once, in increasing order.
// Off the lattice (--jitter J --seed S) Eq. 12 stays stable but stops converging (its Eq. 10
// slope error times O(1/h): docs/findings.md, finding 6); --method fd converges at order 2,
// --method sbp (the summation-by-parts first derivative twice, energy-decreasing by
// construction) at about order 1, --method sbp2 (the one exact for quadratics, twice, with a
// damping of the odd-even modes; alone it takes its own h, 2.5 dx, and heun, which removes
// forward Euler's own O(dt) error, about 1e-5 at n = 161 for every method) at order 2 to 3
// without a mesh, 4 to 7 times below fd at n = 161 (docs/findings-record.md, finding 8).
//
// Build and run:   make && ./examples/fig5_heat
// Sample runs:     ./examples/fig5_heat --case insulated --boundary paper -o out/fig5_paper.csv
//                  ./examples/fig5_heat --n 21 --times 0.001,0.01 -o -
//                  ./examples/fig5_heat --dt-factor 1.05     (stops: exit status 3)
//                  ./examples/fig5_heat --jitter 0.3 --seed 1 --method fd
//                  ./examples/fig5_heat --jitter 0.3 --seed 1 --method sbp2 --h-ratio 2.5 --n 161 --integrator heun
// Writes CSV:      case,t,x,T,T_exact   (one row per case, output time and particle)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "examples/support/band_width.hpp"
#include "examples/support/estimate.hpp"
#include "examples/scenes/rod.hpp"
#include "sph.hpp"

namespace {

// The run as the flags ask for it: the scene's parameters (rod::Config, the paper's by default),
// the cases of Fig. 5 to run, and what to write.
struct Options {
  rod::Config cfg;
  std::string which = "both";  // both-hot | insulated | both
  long n = long(cfg.n);
  std::string integrator = "euler", boundary = "ghost", weight = "absgrad", method = "cspm";
  std::string output = "out/fig5_heat.csv";
  bool progress = false, own_h = false, own_integrator = false;  // sbp2's own h and integrator (configure)
  ex::EstimateFlags est;  // --kernel, --graded, --jitter, --seed
  std::vector<std::pair<std::string, rod::Case>> cases;
  sph::Vec times;  // the distinct output times, sorted
};

ex::Cli command_line(Options& o) {
  rod::Config& cfg = o.cfg;
  ex::Cli cli("fig5_heat",
              "Fig. 5: heat conduction in a rod (Eq. 16, 17, Eq. 12) against the Fourier series.\n"
              "Usage: fig5_heat [options]");
  cli.choice("--case", o.which, {"both-hot", "insulated", "both"},
             "Fig. 5a (T = 1 at both ends), Fig. 5b (T(0) = 1, T_x(L) = 0), or both");
  cli.integer("--n", o.n, 3, 1000000, "particles on [0, L], both ends included");
  cli.real("--h-ratio", cfg.h_ratio, 0.5, 10, "smoothing length h / dx, dx = L / (n - 1) (not for fd: no kernel)", true);
  cli.reals("--times", cfg.times, 0, 1e6, "output times [s], in any order; duplicates are written once", true);
  cli.real("--dt-factor", cfg.dt_factor, 0, 100, "dt as a fraction of the largest stable Euler step 2/rho(kappa D2)", true);
  cli.choice("--integrator", o.integrator, {"euler", "symplectic", "leapfrog", "heun"},
             "forward Euler; symplectic = forward Euler for one field; leapfrog = Richardson's two-step scheme; "
             "heun = Euler then the mean of the two rates (second order in time, the same stable dt, two rates a step)");
  cli.choice("--boundary", o.boundary, {"paper", "ghost"},
             "ends: one-sided sums and the slope in Eq. 12 (paper) or mirror particles (not for fd, sbp, sbp2: their ends are their own)");
  cli.choice("--weight", o.weight, {"absgrad", "kernel"}, "Eq. 12's symmetric weight: |dw/dx| (the paper's) or w (cspm only)");
  cli.choice("--method", o.method, rod::method_names(),
             "T_xx: cspm = Eq. 12 (with Eq. 10 inside), fd = three-point differences, sbp (sbp2) = the summation-by-parts "
             "first derivative applied twice (sbp2: the one exact for quadratics, damped; it takes h = 2.5 dx, 2 dx with the "
             "quintic, and heun unless --h-ratio, --integrator are given)");
  o.est.add(cli);
  cli.flag("--progress", o.progress, "show progress on standard error (shown anyway on a terminal for long runs)");
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  return cli;
}

// The flags into the scene's Config, and the cases and distinct output times to run.
void configure(Options& o, const ex::Cli& cli, int argc, char** argv) {
  rod::Config& cfg = o.cfg;
  // sbp2 is what the docs say it is (order 3 in space, 1e-6 at n = 161 on jittered layouts) at
  // its own h (three neighbours a side) and with heun (forward Euler's own O(dt) error is 1e-5
  // at n = 161): those, unless --h-ratio or --integrator say otherwise. The summary says which.
  if (o.method == "sbp2") {
    o.own_h = !ex::given(argc, argv, "--h-ratio");
    o.own_integrator = !ex::given(argc, argv, "--integrator");
    if (o.own_integrator) o.integrator = "heun";
  }
  if (o.method == "fd")
    ex::refuse_unread(cli, argc, argv, o.method, {"--h-ratio", "--kernel", "--weight", "--boundary"},
                      "three-point differences of the nearest neighbours, mirrored at the ends: no kernel");
  if (o.method == "sbp" || o.method == "sbp2")
    ex::refuse_unread(cli, argc, argv, o.method, {"--weight", "--boundary"}, "its first derivative twice, its ends its own");
  cfg.n = std::size_t(o.n);
  cfg.integrator = o.integrator == "heun"         ? sph::Integrator::heun
                   : o.integrator == "leapfrog"   ? sph::Integrator::leapfrog
                   : o.integrator == "symplectic" ? sph::Integrator::symplectic
                                                  : sph::Integrator::euler;
  cfg.boundary = o.boundary == "paper" ? rod::Boundary::paper : rod::Boundary::ghost;
  cfg.weight = o.weight == "kernel" ? sph::Weight::kernel : sph::Weight::absgrad;
  cfg.method = o.method;
  cfg.kernel = o.est.K();
  cfg.layout = o.est.layout(cli);
  if (o.own_h) cfg.h_ratio = rod::sbp2_h_ratio(cfg.kernel);
  if (o.which != "insulated") o.cases.push_back({"both-hot", rod::Case::both_hot});
  if (o.which != "both-hot") o.cases.push_back({"insulated", rod::Case::insulated});
  o.times = cfg.times;
  std::sort(o.times.begin(), o.times.end());
  o.times.erase(std::unique(o.times.begin(), o.times.end()), o.times.end());
}

// Building the systems, estimated before they are built (the march is estimated once they give
// their time steps): refused when it cannot fit, announced when long (sbp's and sbp2's
// construction grows fast with h). Each case's operator is kept; the construction's own memory
// is held for one case at a time.
void check_build(const Options& o) {
  rod::Config cfg = o.cfg;
  double bytes = 0, seconds = 0, kept = 0;
  for (const auto& c : o.cases) {
    cfg.ends = c.second;
    const ex::BuildCost b = rod::build_cost(cfg);
    bytes = std::max(bytes, b.bytes);
    seconds += b.seconds;
    kept += double(cfg.n) * (rod::own_ends(cfg) ? 16 : 8) * double(ex::band_width(cfg.layout, cfg.n, cfg.h_ratio, cfg.kernel));
  }
  ex::Work(0, 0, 5, bytes + kept).plus(seconds, "building the " + cfg.method + " operators").check("fig5_heat", o.output);
}

// The steps rod::run takes through the output times at a step dt (the last step before each
// shortened to land on it); refuses a runaway count.
double steps_through(const sph::Vec& times, double dt) {
  double steps = 0, t = 0;
  for (double t_out : times) {
    steps += std::max(1.0, std::ceil((t_out - t) / dt * (1 - 1e-9)));
    t = t_out;
  }
  if (times.back() >= dt) ex::step_count(times.back(), dt, "--times / --dt-factor");
  return steps;
}

// The work, estimated before any step: the steps at dt = --dt-factor × 2/(the Gershgorin bound
// of κ D2), a lower bound of the stable step 2/ρ(κ D2) that costs nothing, so the count is an
// upper bound. Only a count beyond ex::max_steps pays for ρ itself (into dt_stable), so that a
// refusal is exact.
void estimate(const Options& o, const std::vector<std::unique_ptr<rod::System>>& systems, std::vector<double>& dt_stable) {
  const rod::Config& cfg = o.cfg;
  const std::size_t cases = o.cases.size();
  std::vector<double> steps(cases, 0);
  double all_steps = 0;
  for (std::size_t k = 0; k < cases; ++k) {
    try {
      steps[k] = steps_through(o.times, cfg.dt_factor * rod::dt_safe(*systems[k]));
    } catch (const std::runtime_error&) {
      steps[k] = INFINITY;
    }
    all_steps += steps[k];
  }
  const bool bounded = all_steps <= ex::max_steps;
  if (!bounded) {  // the bound is too many: count the real steps (or refuse)
    all_steps = 0;
    for (std::size_t k = 0; k < cases; ++k) {
      dt_stable[k] = rod::dt_stable(*systems[k]);
      all_steps += steps[k] = steps_through(o.times, cfg.dt_factor * dt_stable[k]);
    }
    if (all_steps > ex::max_steps)
      throw std::runtime_error("--times / --dt-factor: " + ex::human_count(all_steps) + " steps over the " +
                               std::to_string(cases) + " cases, more than the " + ex::human_count(ex::max_steps) +
                               " a run may take");
  }
  double cost = 0, rows = 0, memory = 0;
  for (std::size_t k = 0; k < cases; ++k) {
    const double N = double(cfg.n), W = double(systems[k]->K.width), T = double(o.times.size());
    const double rates = cfg.integrator == sph::Integrator::heun ? 2 : 1;  // rate evaluations a step
    cost += N * (rates * steps[k] + 500) + N * T * 100;  // the march, ρ (500 iterations), T_exact
    rows += N * T;
    memory += ex::operator_bytes(N, W) + N * T * 24;  // κ D2, the profiles (T, T_exact)
  }
  memory += 3 * ex::operator_bytes(double(cfg.n), double(systems[0]->K.width)) + 200 * double(cfg.n);
  ex::Work(cost, rows, 5, memory)
      .noting(bounded ? "at most: steps counted with a lower bound of the stable dt" : "")
      .check("fig5_heat", o.output);
}

// The step of each case, --dt-factor × 2/ρ(κ D2) (ρ by power iteration on the assembled operator,
// into dt_stable), and the total of steps (for the progress). A warning comes first when the step
// exceeds the predicted limit (--dt-factor > 1) or the integrator is Richardson's leapfrog, which
// has no stable step.
double time_steps(const Options& o, const std::vector<std::unique_ptr<rod::System>>& systems, std::vector<double>& dt_stable) {
  const rod::Config& cfg = o.cfg;
  if (cfg.integrator == sph::Integrator::leapfrog)
    std::fprintf(stderr, "fig5_heat: warning: leapfrog (Richardson's two-step scheme) grows on diffusion for every "
                         "dt, so --dt-factor %g will too; use --integrator euler or heun\n", cfg.dt_factor);
  double total = 0;
  for (std::size_t k = 0; k < o.cases.size(); ++k) {
    const std::string& name = o.cases[k].first;
    if (dt_stable[k] == 0) dt_stable[k] = rod::dt_stable(*systems[k]);
    // A first output time shorter than one step is one shortened step from the initial state:
    // a first-order answer, said so (a coarse run, n = 11, has steps longer than 0.1 ms).
    if (o.times.front() < cfg.dt_factor * dt_stable[k])
      std::fprintf(stderr, "fig5_heat: note: case %s: the first output time %g s is shorter than one time step dt = "
                   "%.4g s: its profile is a single shortened forward step from the initial state\n",
                   name.c_str(), o.times.front(), cfg.dt_factor * dt_stable[k]);
    total += steps_through(o.times, cfg.dt_factor * dt_stable[k]);
    if (cfg.dt_factor > 1) {
      std::fprintf(stderr, "fig5_heat: warning: case %s: --dt-factor %g asks for dt = %.6g s, above the predicted "
                           "stability limit of forward Euler 2/rho(kappa D2) = %.6g s; expect growth\n",
                   name.c_str(), cfg.dt_factor, cfg.dt_factor * dt_stable[k], dt_stable[k]);
    } else if (cfg.dt_factor > 0.99 && cfg.integrator != sph::Integrator::leapfrog) {
      std::fprintf(stderr, "fig5_heat: warning: case %s: --dt-factor %g is at the predicted limit, which power "
                           "iteration over-estimates slightly (docs/stability.md): the highest modes may grow slowly; use 0.99 or less\n",
                   name.c_str(), cfg.dt_factor);
    }
  }
  return total;
}

// March Eq. 16 for each case; a run that grew stops the program (status 3) before any file is written.
std::vector<rod::Result> march(Options& o, const std::vector<std::unique_ptr<rod::System>>& systems,
                               const std::vector<double>& dt_stable, double total) {
  std::vector<rod::Result> results;
  ex::Progress shown(total, o.progress);
  double done = 0;
  for (std::size_t k = 0; k < o.cases.size(); ++k) {
    results.push_back(rod::run(*systems[k], dt_stable[k], [&](std::size_t steps) { shown.tick(done + double(steps)); }));
    const rod::Result& R = results.back();
    done += double(R.steps);
    if (R.blew_up) {
      o.cfg.ends = o.cases[k].second;
      std::fprintf(stderr,
                   "fig5_heat: case %s grew without bound at step %zu (t = %.4g s, dt = %.4g s): |T| above %g or not "
                   "finite.\nLikely cause: %s\n",
                   o.cases[k].first.c_str(), R.blowup_step, R.blowup_time, R.dt, o.cfg.blowup * o.cfg.T_hot,
                   rod::blowup_cause(o.cfg).c_str());
      throw ex::Exit{3};
    }
  }
  shown.tick(total);
  return results;
}

// The largest error against the exact solution at each output time.
void summary(std::FILE* r, const std::vector<rod::Result>& results, const Options& o) {
  const rod::Config& cfg = o.cfg;
  std::fprintf(r, "Fig. 5: %zu particles (%s), h = %g dx%s, %s kernel, %s weight, %s ends, %s%s, %s\n", cfg.n,
               cfg.layout.describe().c_str(), cfg.h_ratio, o.own_h ? " (sbp2's own)" : "", cfg.kernel.name,
               o.weight.c_str(), rod::own_ends(cfg) ? "summation-by-parts" : o.boundary.c_str(), o.integrator.c_str(),
               o.own_integrator ? " (sbp2's own)" : "", o.method.c_str());
  for (std::size_t k = 0; k < o.cases.size(); ++k) {
    const rod::Result& R = results[k];
    std::fprintf(r, "  %s: dt = %.4g s = %g x the stable step 2/rho(kappa D2) = %.4g s; %zu steps\n",
                 o.cases[k].first.c_str(), R.dt, cfg.dt_factor, R.dt_stable, R.steps);
    std::fprintf(r, "    %12s %16s\n", "t [s]", "max |T - T_exact|");
    for (const rod::Profile& P : R.profiles) std::fprintf(r, "    %12g %16.4e\n", P.t, P.max_error);
  }
  bool falls = true;  // said only when it holds: the first output time has every case's largest error
  for (const rod::Result& R : results)
    for (const rod::Profile& P : R.profiles) falls = falls && P.max_error <= R.profiles.front().max_error;
  if (falls)
    std::fprintf(r, "  the error is largest at the first times, where the front entering from a hot end is steepest, "
                 "and falls as the rod warms%s\n", cfg.integrator == sph::Integrator::heun ? ""
                 : "; forward Euler adds its own O(dt) (--integrator heun is second order in time)");
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("fig5_heat", [&] {
    // 1. Parameters: the paper's (rod::Config) unless a flag says otherwise.
    Options o;
    ex::Cli cli = command_line(o);
    cli.parse(argc, argv);
    configure(o, cli, argc, argv);
    ex::Output out(o.output);  // opened now: a path that cannot be written fails before the work

    // 2. The systems (Eq. 12 assembled once per case), their build and the work estimated first.
    check_build(o);
    std::vector<std::unique_ptr<rod::System>> systems;
    for (const auto& c : o.cases) {
      o.cfg.ends = c.second;
      systems.push_back(std::make_unique<rod::System>(o.cfg));
    }
    std::vector<double> dt_stable(o.cases.size(), 0);  // 2/ρ(κ D2), once computed
    estimate(o, systems, dt_stable);

    // 3. The time step of each case, 4. the march.
    const double total = time_steps(o, systems, dt_stable);
    const std::vector<rod::Result> results = march(o, systems, dt_stable, total);

    // 5. The profiles, one row per case, time and particle; 6. the summary.
    out.line("case,t,x,T,T_exact");
    for (std::size_t k = 0; k < o.cases.size(); ++k)
      for (const rod::Profile& P : results[k].profiles)
        for (std::size_t I = 0; I < P.T.size(); ++I)
          out.row({P.t, results[k].x[I], P.T[I], P.T_exact[I]}, o.cases[k].first);
    const std::string path = out.commit();
    summary(out.report(), results, o);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
