// tradeoff — a work–precision study of the two dynamic scenes of Sec. 5: the stress wave in a
// bar (Fig. 4, examples/bar.hpp) and heat conduction in a rod (Fig. 5a, examples/rod.hpp).
// It sweeps the number of particles n, h/Δx, the integrator and the boundary treatment, and for
// every run records the error against the exact solution, the wall time, the steps and the time
// per particle-step; then it prints, for a few target errors, the cheapest run that reaches each.
//
// Three ways to compute the derivatives, in the same sweep, so that the trade is seen against
// what a user would otherwise do:
//   cspm    — Eq. 10 (bar) / Eq. 12 (rod) built once as a sparse sph::Operator, one apply() per
//             rate evaluation;
//   literal — the paper's sums over ALL J with the kernel recomputed at every step, O(N²) per
//             step: the same numbers as cspm (to round-off), so it is run only where it is
//             affordable, n ≤ 201 (bar) and n ≤ 101 (rod) by default (--literal-max-bar/-rod);
//   fd      — the textbook 2nd-order central differences at the same n, same integrator and
//             boundary treatment; fd has no smoothing length: its rows carry h_ratio = nan.
//
// The error of a run:
//   bar — relative L1 error of σ at mid-bar against the method of images over every step of
//         [0, t_end], bar::Result::l1. The sweep's t_end is 40 µs (2.16 transits L/c: the pulse
//         crosses the probe twice, at 9.3 µs and back from the fixed end at 27.8 µs), not the
//         figure's 150 µs: at n = 6401 that window alone would be 172k steps per run.
//   rod — max_I |T_I − T_exact| at t = 0.5 ms (= 0.05 L²/κ, both ends hot), rod::Profile::max_error,
//         with the rod's Δt = 0.5 × the largest stable forward-Euler step (its default). One time
//         can flatter a scheme whose error changes sign near it: at t = 1 ms the paper's ends with
//         h/Δx = 1 look third order (their error at mid-rod passes through zero there); at 0.5 ms
//         every setting shows its steady second order.
// The wall time is that of the whole bar::run / rod::run call, i.e. everything a user pays for
// one run: building the operators, for the rod the power iteration that fixes Δt (1000 operator
// applies: 80 % of a run at n = 51, 25 % at n = 201), marching, the error bookkeeping; the
// modal reference is off (cfg.modes = 0). It is the median of --repeats runs; a run longer than
// --long seconds is timed once (the CSV's repeats column says how often).
// ns_per_particle_step = wall / (n·steps).
// Integrators: the bar sweeps leapfrog, symplectic and euler; the rod sweeps euler and
// leapfrog (symplectic Euler is forward Euler for one field, so it would repeat the euler rows).
// Runs that blow up (forward Euler on the bar, the paper's ends with h/Δx ≥ 1.5 on the bar at n ≥ 101,
// leapfrog — Richardson's scheme — on the rod) stop at the first sign of growth and are written
// with error = inf and blew_up = 1, steps = the steps taken; they never count as the cheapest.
// (A run that grows but stays below the scene's blow-up threshold over the window, e.g. the bar's
// paper ends at h/Δx = 1.2, keeps its finite, large error.)
//
// What to look at: at h/Δx = 1 on a uniform layout the support 2h = 2Δx holds only the two
// neighbours, and Eq. 10 and Eq. 12 become the central differences: cspm with ghost ends and fd
// give the same errors (the summary checks it). A larger h smooths more and costs more (5 to 9
// entries per row): on the bar's discontinuous pulse the error grows with h, so fd — or cspm at
// h = Δx — is the cheapest at every target, and the error falls only like n^−0.44 (0.06 at
// n = 6401). On the rod the paper's one-sided ends at h/Δx = 1 are 3–4× more accurate than fd at
// the same n: the half cell of the end particle makes the row next to a hot end 8/9 of the
// 3-point Laplacian, an O(1) slip in one row whose O(Δx²) effect happens to offset the interior
// error of forward Euler — a cancellation, not a better consistency.
// The machine is shared: compare times within one sweep, as ratios, not across sweeps.
//
// Build and run:   make && ./examples/tradeoff          (the full sweep, about 1.5 min on 2 cores)
// Sample runs:     ./examples/tradeoff --quick -o -     (under a second: the smoke test)
//                  ./examples/tradeoff --scene bar --bar-n 101,201,401 --h-ratios 1.2 -o out/bar.csv
//                  ./examples/tradeoff --scene rod --rod-case insulated
// Writes CSV:      scene,method,boundary,integrator,n,h_ratio,dt,steps,wall_s,ns_per_particle_step,
//                  error,blew_up,repeats,t_end   (one row per run; dt, wall_s in s; t_end in s: the
//                  bar's window, the rod's time of the error; scene rod-insulated for --rod-case insulated)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "bar.hpp"
#include "common.hpp"
#include "rod.hpp"
#include "sph.hpp"

namespace {

using Clock = std::chrono::steady_clock;
const double inf = std::numeric_limits<double>::infinity();

struct Row {  // one run, one line of the CSV
  std::string scene, method, boundary, integrator;
  std::size_t n = 0;
  double h_ratio = NAN, dt = 0;
  std::size_t steps = 0;
  double wall_s = 0, error = inf;
  bool blew_up = false;
  int repeats = 0;
  double t_end = 0;
  double ns_per_particle_step() const { return steps ? wall_s / (double(n) * double(steps)) * 1e9 : NAN; }
};

// Calls run() up to `repeats` times and returns the last result; wall = the median time.
// A run that blew up or took longer than long_s is not repeated.
template <class Result, class Run>
Result timed(const Run& run, int repeats, double long_s, double& wall, int& done) {
  std::vector<double> t;
  Result R;
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = Clock::now();
    R = run();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    if (R.blew_up || t[0] > long_s) break;
  }
  std::sort(t.begin(), t.end());
  const std::size_t m = t.size();
  wall = m % 2 ? t[m / 2] : (t[m / 2 - 1] + t[m / 2]) / 2;
  done = int(m);
  return R;
}

const char* name(sph::Integrator i) {
  return i == sph::Integrator::euler ? "euler" : i == sph::Integrator::symplectic ? "symplectic" : "leapfrog";
}

std::vector<std::size_t> sizes(const ex::Cli& cli, const std::string& flag, const std::vector<double>& v) {
  std::vector<std::size_t> n;
  for (double x : v) {
    if (x != std::floor(x)) cli.error(flag + " expects whole numbers of particles, got " + ex::fmt(x));
    n.push_back(std::size_t(x));
  }
  return n;
}

// The cheapest (least wall time) run of `scene` with error ≤ target, optionally of one method.
const Row* cheapest(const std::vector<Row>& rows, const std::string& scene, double target,
                    const std::string& method = "") {
  const Row* best = nullptr;
  for (const Row& r : rows)
    if (r.scene == scene && !r.blew_up && r.error <= target && (method.empty() || r.method == method))
      if (!best || r.wall_s < best->wall_s) best = &r;
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("tradeoff", [&] {
    // 1. Parameters (the scenes' own data — E, ρ, L, κ, the pulse — are in bar::Config and rod::Config).
    std::string scene = "both";                                     // bar | rod | both
    std::vector<double> bar_n = {51, 101, 201, 401, 801, 1601, 3201, 6401};  // particles [-]
    std::vector<double> rod_n = {11, 21, 51, 101, 201, 401, 801};           // particles [-]
    std::vector<double> hs = {1, 1.2, 1.5, 2};                      // smoothing lengths h/Δx [-]
    double bar_t_end = 40e-6;                                       // bar: end of the window [s]
    double rod_t = 5e-4;                                            // rod: time of the error [s]
    std::string rod_case = "both-hot";                              // rod: Fig. 5a or 5b
    long literal_max_bar = 201, literal_max_rod = 101;              // literal only up to these n
    long repeats = 3;                                               // timings per run (median)
    double long_s = 0.5;                                            // runs longer than this [s]: timed once
    std::vector<double> bar_targets = {0.3, 0.2, 0.1, 0.07, 0.03};  // relative L1 errors [-]
    std::vector<double> rod_targets = {1e-2, 1e-3, 1e-4, 1e-5};     // max |T − T_exact| [K]
    bool quick = false;
    std::string output = "out/tradeoff.csv";
    ex::Cli cli("tradeoff",
                "Work-precision study of the bar (Fig. 4) and the rod (Fig. 5): error against wall time for\n"
                "CSPM and two baselines (literal O(N^2) sums, central differences), over n, h/dx, integrator\n"
                "and boundary treatment.\n"
                "Usage: tradeoff [options]");
    cli.choice("--scene", scene, {"bar", "rod", "both"}, "which scene(s) to sweep");
    cli.reals("--bar-n", bar_n, 3, 1e7, "bar: particle counts");
    cli.reals("--rod-n", rod_n, 3, 1e7, "rod: particle counts");
    cli.reals("--h-ratios", hs, 0.5, 10, "smoothing lengths h / dx (cspm and literal)");
    cli.real("--bar-t-end", bar_t_end, 0, 1, "bar: end of the run and of the L1 window [s]", true);
    cli.real("--rod-t", rod_t, 0, 1e3, "rod: the time at which the largest error is taken [s]", true);
    cli.choice("--rod-case", rod_case, {"both-hot", "insulated"}, "rod: Fig. 5a (both ends hot) or 5b (x = L insulated)");
    cli.integer("--literal-max-bar", literal_max_bar, 0, 10000000, "bar: run literal only for n up to this");
    cli.integer("--literal-max-rod", literal_max_rod, 0, 10000000, "rod: run literal only for n up to this");
    cli.integer("--repeats", repeats, 1, 1000, "timings per run; the median is kept");
    cli.real("--long", long_s, 0, 1e6, "a run longer than this [s] is timed once");
    cli.reals("--bar-targets", bar_targets, 0, 1e6, "bar: target errors of the summary table", true);
    cli.reals("--rod-targets", rod_targets, 0, 1e6, "rod: target errors of the summary table", true);
    cli.flag("--quick", quick, "a small sweep of a few seconds (n <= 101 bar, <= 41 rod; one timing each); "
             "other flags still apply on top of it");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    // --quick changes the defaults, so it is read first and the other flags apply on top of it.
    for (int i = 1; i < argc; ++i)
      if (std::string(argv[i]) == "--quick") {
        bar_n = {51, 101}, rod_n = {11, 21, 41}, hs = {1, 1.5};
        literal_max_bar = 51, literal_max_rod = 21, repeats = 1;
      }
    cli.parse(argc, argv);
    const std::vector<std::size_t> bar_sizes = sizes(cli, "--bar-n", bar_n), rod_sizes = sizes(cli, "--rod-n", rod_n);
    const std::string rod_scene = rod_case == "both-hot" ? "rod" : "rod-insulated";

    // 2. The grid: every scene × n × boundary × integrator × method × h/Δx (fd: no h).
    std::vector<Row> rows;
    const auto t_sweep = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t_sweep).count(); };
    auto progress = [&](const std::string& what, std::size_t n, std::size_t runs, double since) {
      std::fprintf(stderr, "tradeoff: %-13s n = %5zu: %3zu runs in %6.2f s (total %6.1f s)\n", what.c_str(), n, runs,
                   elapsed() - since, elapsed());
    };
    const sph::Integrator bar_integrators[] = {sph::Integrator::leapfrog, sph::Integrator::symplectic,
                                               sph::Integrator::euler};
    const sph::Integrator rod_integrators[] = {sph::Integrator::euler, sph::Integrator::leapfrog};
    const char* methods[] = {"cspm", "fd", "literal"};
    const char* boundaries[] = {"ghost", "paper"};

    // 3. The bar: Eq. 13 marched to t_end, the L1 error of σ at the probe.
    if (scene != "rod")
      for (std::size_t n : bar_sizes) {
        const double since = elapsed();
        const std::size_t before = rows.size();
        for (const char* boundary : boundaries)
          for (sph::Integrator integrator : bar_integrators)
            for (const std::string method : methods) {
              if (method == "literal" && long(n) > literal_max_bar) continue;
              for (double h : method == "fd" ? std::vector<double>{NAN} : hs) {
                bar::Config cfg;
                cfg.n = n, cfg.t_end = bar_t_end, cfg.modes = 0, cfg.integrator = integrator;
                if (method != "fd") cfg.h_ratio = h;
                cfg.boundary = std::string(boundary) == "paper" ? bar::Boundary::paper : bar::Boundary::ghost;
                cfg.method = method == "cspm" ? bar::Method::cspm : method == "fd" ? bar::Method::fd : bar::Method::literal;
                Row r{"bar", method, boundary, name(integrator), n, h};
                const bar::Result R = timed<bar::Result>([&] { return bar::run(cfg); }, int(repeats), long_s, r.wall_s, r.repeats);
                r.dt = R.dt, r.steps = R.steps, r.blew_up = R.blew_up, r.error = R.blew_up ? inf : R.l1;
                r.t_end = cfg.t_end;
                rows.push_back(r);
              }
            }
        progress("bar", n, rows.size() - before, since);
      }

    // 4. The rod: Eq. 16 marched to rod_t, the largest error there.
    if (scene != "bar")
      for (std::size_t n : rod_sizes) {
        const double since = elapsed();
        const std::size_t before = rows.size();
        for (const char* boundary : boundaries)
          for (sph::Integrator integrator : rod_integrators)
            for (const std::string method : methods) {
              if (method == "literal" && long(n) > literal_max_rod) continue;
              for (double h : method == "fd" ? std::vector<double>{NAN} : hs) {
                rod::Config cfg;
                cfg.n = n, cfg.times = {rod_t}, cfg.integrator = integrator;
                cfg.ends = rod_case == "both-hot" ? rod::Case::both_hot : rod::Case::insulated;
                if (method != "fd") cfg.h_ratio = h;
                cfg.boundary = std::string(boundary) == "paper" ? rod::Boundary::paper : rod::Boundary::ghost;
                cfg.method = method == "cspm" ? rod::Method::cspm : method == "fd" ? rod::Method::fd : rod::Method::literal;
                Row r{rod_scene, method, boundary, name(integrator), n, h};
                const rod::Result R = timed<rod::Result>([&] { return rod::run(cfg); }, int(repeats), long_s, r.wall_s, r.repeats);
                r.dt = R.dt, r.steps = R.steps, r.blew_up = R.blew_up || R.profiles.empty();
                r.error = r.blew_up ? inf : R.profiles.back().max_error;
                r.t_end = rod_t;
                rows.push_back(r);
              }
            }
        progress(rod_scene, n, rows.size() - before, since);
      }
    const double sweep_s = elapsed();

    // 5. One row per run.
    ex::Output out(output);
    out.line("scene,method,boundary,integrator,n,h_ratio,dt,steps,wall_s,ns_per_particle_step,error,blew_up,repeats,t_end");
    for (const Row& r : rows)
      out.row({double(r.n), r.h_ratio, r.dt, double(r.steps), r.wall_s, r.ns_per_particle_step(), r.error,
               double(r.blew_up), double(r.repeats), r.t_end},
              r.scene + "," + r.method + "," + r.boundary + "," + r.integrator);
    const std::string path = out.commit();

    // 6. Summary: for each target error the cheapest run that reaches it, and the cheapest of
    //    each method; then the check that literal reproduces cspm.
    std::FILE* o = out.report();
    std::fprintf(o, "tradeoff: %zu runs in %.1f s (median of up to %ld timings each; runs over %g s timed once)\n",
                 rows.size(), sweep_s, repeats, long_s);
    auto table = [&](const std::string& sc, const std::vector<double>& targets, const char* what) {
      std::size_t blown = 0, count = 0;
      for (const Row& r : rows) count += r.scene == sc, blown += r.scene == sc && r.blew_up;
      if (!count) return;
      std::fprintf(o, "\n%s: %s; %zu runs, %zu blew up (error = inf, never the cheapest)\n", sc.c_str(), what, count, blown);
      std::fprintf(o, "  %-8s  %-7s %-5s %-10s %5s %5s %7s %10s %10s | %-33s\n", "target", "method", "ends", "integrator",
                   "n", "h/dx", "steps", "wall [s]", "error", "cheapest cspm / fd / literal [s]");
      for (double target : targets) {
        const Row* b = cheapest(rows, sc, target);
        if (!b) {
          double best = inf;
          for (const Row& r : rows)
            if (r.scene == sc && !r.blew_up) best = std::min(best, r.error);
          std::fprintf(o, "  %-8g  not reached (smallest error of the sweep: %.3g)\n", target, best);
          continue;
        }
        std::string per;
        for (const char* m : methods) {
          const Row* c = cheapest(rows, sc, target, m);
          char buf[32];
          std::snprintf(buf, sizeof buf, "%s%.3g", per.empty() ? "" : " / ", c ? c->wall_s : NAN);
          per += c ? buf : std::string(per.empty() ? "" : " / ") + "-";
        }
        std::fprintf(o, "  %-8g  %-7s %-5s %-10s %5zu %5s %7zu %10.3g %10.3g | %s\n", target, b->method.c_str(),
                     b->boundary.c_str(), b->integrator.c_str(), b->n,
                     std::isnan(b->h_ratio) ? "-" : ex::fmt(b->h_ratio).c_str(), b->steps, b->wall_s, b->error,
                     per.c_str());
      }
    };
    char bar_what[160], rod_what[160];
    std::snprintf(bar_what, sizeof bar_what, "relative L1 error of sigma at mid-bar over [0, %g us]", bar_t_end * 1e6);
    std::snprintf(rod_what, sizeof rod_what, "max |T - T_exact| at t = %g s (%s)", rod_t, rod_case.c_str());
    table("bar", bar_targets, bar_what);
    table(rod_scene, rod_targets, rod_what);

    // literal and cspm compute the same sums: their errors agree to round-off, and literal's cost
    // per particle-step grows with n.
    double worst = 0, slow = 0;
    std::size_t pairs = 0;
    for (const Row& l : rows)
      if (l.method == "literal" && !l.blew_up)
        for (const Row& c : rows)
          if (c.method == "cspm" && c.scene == l.scene && c.boundary == l.boundary && c.integrator == l.integrator &&
              c.n == l.n && c.h_ratio == l.h_ratio && !c.blew_up) {
            worst = std::max(worst, std::abs(l.error - c.error) / c.error), ++pairs;
            slow = std::max(slow, l.wall_s / c.wall_s);
          }
    if (pairs)
      std::fprintf(o, "\nliteral vs cspm over %zu matching runs: largest relative difference of the error %.2g "
                   "(round-off, grown over the steps); literal up to %.0fx slower\n", pairs, worst, slow);
    // At h = Δx the CSPM rows are the central differences: cspm (ghost ends) reproduces fd.
    // (The error is a difference of nearby numbers: on the rod at n = 801 it is 1e-6 of T, so a
    // round-off of 1e-13 in T after 10⁵ steps shows as 1e-7 of it; hence the absolute figure too.)
    double worst_abs = 0;
    worst = 0, pairs = 0;
    for (const Row& f : rows)
      if (f.method == "fd" && f.boundary == "ghost" && !f.blew_up)
        for (const Row& c : rows)
          if (c.method == "cspm" && c.h_ratio == 1 && c.scene == f.scene && c.boundary == f.boundary &&
              c.integrator == f.integrator && c.n == f.n && !c.blew_up) {
            worst = std::max(worst, std::abs(c.error - f.error) / f.error), ++pairs;
            worst_abs = std::max(worst_abs, std::abs(c.error - f.error));
          }
    if (pairs)
      std::fprintf(o, "cspm at h/dx = 1 vs fd, ghost ends, over %zu matching runs: the errors differ by at most %.2g "
                   "(%.2g of the error): the same scheme\n", pairs, worst_abs, worst);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
