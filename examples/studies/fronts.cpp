// fronts — the remedies for the ringing of Fig. 4's square pulse, measured side by side on the
// bar (Eq. 13, examples/scenes/bar.hpp) at the paper's n = 501 and 150 µs: artificial viscosity
// (--viscosity α on cspm with mirrors and on sbp, α swept) and the Riemann flux between
// neighbours (riemann.hpp) with each limiter, on the characteristic variables σ ∓ ρc v and, for
// mc, on σ and v apart. Per run: the relative L1 error of σ at mid-bar against the method of
// images and the largest |σ| there (exact 1 GPa: above it is overshoot, the ringing), for the
// paper's square pulse and the smooth sin² one (a remedy that smears a smooth wave is no remedy).
// docs/findings.md, finding 9, reads the table.
// What to look at: viscosity trades overshoot for L1 (a linear dissipation cannot have both:
// Godunov's theorem); riemann with a limiter on the characteristic variables has neither; limited
// on σ and v apart it overshoots; superbee is best on the step and worst on the smooth pulse.
//
// Build and run:   make examples/fronts && ./examples/fronts           (about a minute on 2 cores)
// Sample runs:     ./examples/fronts --quick                          (n = 101: seconds)
//                  ./examples/fronts --alphas 0,0.5,1 --layouts uniform,jitter0.3 -o -
// Writes CSV:      out/fronts.csv: method,limiter,variables,alpha,layout,pulse,n,l1,peak_GPa,grew
//                  (one row per run; a run that grew has l1 and peak inf)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "examples/scenes/bar.hpp"
#include "examples/studies/layout_list.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "examples/support/parallel.hpp"
#include "examples/support/estimate.hpp"
#include "examples/operators/layout.hpp"

namespace {

struct Run {
  std::string method, limiter, variables, layout;
  double alpha;
  bar::Pulse pulse;
  methods::Layout where;
  double l1 = NAN, peak = NAN;
  bool grew = false;
  std::string label() const {  // the method as the table names it
    if (method != "riemann") return method + (alpha > 0 ? " a=" + ex::fmt(alpha, 3) : " a=0");
    return "riemann " + limiter + (variables == "primitive" ? " (sigma, v)" : "");
  }
};

}  // namespace

int main(int argc, char** argv) {
  return ex::run("fronts", [&] {
    // 1. Parameters.
    long n = 501, seed = 1;
    std::vector<double> alphas = {0, 0.1, 0.25, 0.5, 1, 1.5, 2};
    std::string layout_list = "uniform,graded,jitter0.2,jitter0.45", output = "out/fronts.csv";
    bool quick = false, progress = false;
    ex::Cli cli("fronts",
                "Fig. 4's square pulse without ringing: artificial viscosity (alpha swept) against the Riemann flux\n"
                "with each limiter, L1 and overshoot at mid-bar, square and smooth pulse.\n"
                "Usage: fronts [options]");
    cli.integer("--n", n, 3, 100000, "particles on [0, L]");
    cli.reals("--alphas", alphas, 0, 100, "viscosity alphas for cspm (mirrors) and sbp; 0: none");
    cli.text("--layouts", layout_list, "LIST", "comma-separated uniform, graded, jitterJ (0 < J < 0.5)");
    cli.integer("--seed", seed, 0, 2147483647, "seed of the jittered layouts");
    cli.flag("--quick", quick, "a sweep of seconds: n = 101, alphas 0,0.5,1, layouts uniform,jitter0.45 (flags given win)");
    cli.flag("--progress", progress, "show progress on standard error (shown anyway on a terminal for long runs)");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);
    if (quick) {
      if (!ex::given(argc, argv, "--n")) n = 101;
      if (!ex::given(argc, argv, "--alphas")) alphas = {0, 0.5, 1};
      if (!ex::given(argc, argv, "--layouts")) layout_list = "uniform,jitter0.45";
    }
    const std::vector<ex::NamedLayout> named = ex::layouts(cli, layout_list, unsigned(seed));
    std::vector<std::string> layouts;
    std::vector<methods::Layout> where;
    for (const ex::NamedLayout& L : named) {
      layouts.push_back(L.name);
      where.push_back(L.layout);
    }
    ex::Output out(output);  // opened now: a path that cannot be written fails before the work

    // 2. The runs: every layout and pulse; viscosity on cspm (mirrors) and sbp at every alpha,
    //    riemann with every limiter on the characteristic variables and mc on the primitive ones.
    std::vector<Run> runs;
    for (std::size_t k = 0; k < layouts.size(); ++k)
      for (bar::Pulse pulse : {bar::Pulse::square, bar::Pulse::smooth}) {
        for (const char* m : {"cspm", "sbp"})
          for (double a : alphas) runs.push_back({m, "", "", layouts[k], a, pulse, where[k]});
        for (const char* lim : {"none", "minmod", "vanleer", "mc", "superbee"})
          runs.push_back({"riemann", lim, "characteristic", layouts[k], 0, pulse, where[k]});
        runs.push_back({"riemann", "mc", "primitive", layouts[k], 0, pulse, where[k]});
      }
    bar::Config base;
    base.n = std::size_t(n);
    base.modes = 0;
    const std::size_t steps = ex::step_count(base.t_end, bar::time_step(base), "--n");
    double cost = 0;
    for (const Run& r : runs) cost += (r.method == "riemann" ? 3 : 1) * double(n) * double(steps);
    const double threads = double(methods::worker_threads());
    ex::Work(cost, double(runs.size()), 10, threads * (400 * double(n) + 40 * double(steps)))
        .ns_each(10 / threads).noting("on " + std::to_string(methods::worker_threads()) + " threads")
        .check("fronts", output);
    ex::Progress shown(double(runs.size()), progress);

    // 3. Every run, on every core (a run that grows is a result: l1 and peak inf).
    methods::parallel_for(runs.size(), [&](std::size_t i) {
      Run& r = runs[i];
      bar::Config cfg = base;
      cfg.method = r.method;
      cfg.pulse = r.pulse;
      cfg.layout = r.where;
      cfg.viscosity = r.alpha;
      if (r.method == "riemann") {
        cfg.limiter = r.limiter;
        cfg.primitive = r.variables == "primitive";
      }
      const bar::Result R = bar::run(cfg);
      r.grew = R.blew_up;
      r.l1 = R.blew_up ? INFINITY : R.l1;
      r.peak = R.blew_up ? INFINITY : R.max_probe;
    }, [&](std::size_t k) { shown.tick(double(k)); });
    shown.tick(double(runs.size()));

    // 4. The CSV.
    out.line("method,limiter,variables,alpha,layout,pulse,n,l1,peak_GPa,grew");
    for (const Run& r : runs)
      out.row({double(n), r.l1, r.peak * 1e-9, double(r.grew)},
              r.method + "," + r.limiter + "," + r.variables + "," + ex::fmt(r.alpha) + "," + r.layout + "," +
                  bar::pulse_name(r.pulse));
    const std::string path = out.commit();

    // 5. Summary: per method, the square pulse's L1 and peak and the smooth pulse's L1 on each
    //    layout; then per method the best square-pulse L1 over the alphas and its overshoot.
    std::FILE* f = out.report();
    std::fprintf(f, "Fig. 4 at n = %ld over %g us: relative L1 of sigma at mid-bar (exact: images) and the largest |sigma| there\n"
                 "(exact 1 GPa), square pulse and smooth; grew: the run blew up (cspm off the lattice)\n",
                 n, base.t_end * 1e6);
    std::string head = "  method                ";
    for (const std::string& L : layouts) head += " | " + L + std::string(L.size() < 21 ? 21 - L.size() : 0, ' ');
    std::fprintf(f, "%s\n", head.c_str());
    std::string sub = "                        ";
    for (std::size_t k = 0; k < layouts.size(); ++k) sub += " |  L1 sq   peak  L1 sm ";
    std::fprintf(f, "%s\n", sub.c_str());
    const auto find = [&](const Run& like, const std::string& L, bar::Pulse P) -> const Run* {
      for (const Run& r : runs)
        if (r.label() == like.label() && r.layout == L && r.pulse == P) return &r;
      return nullptr;
    };
    for (const Run& r : runs) {
      if (r.layout != layouts[0] || r.pulse != bar::Pulse::square) continue;  // one line per method
      std::string line;
      char cell[64];
      std::snprintf(cell, sizeof cell, "  %-22s", r.label().c_str());
      line = cell;
      for (const std::string& L : layouts) {
        const Run *sq = find(r, L, bar::Pulse::square), *sm = find(r, L, bar::Pulse::smooth);
        if (sq->grew) std::snprintf(cell, sizeof cell, " |   grew       ");
        else std::snprintf(cell, sizeof cell, " | %6.4f %6.4f", sq->l1, sq->peak * 1e-9);
        line += cell;
        if (sm->grew) std::snprintf(cell, sizeof cell, "   grew ");
        else std::snprintf(cell, sizeof cell, " %6.4f ", sm->l1);
        line += cell;
      }
      std::fprintf(f, "%s\n", line.c_str());
    }
    for (const char* m : {"cspm", "sbp"})
      for (const std::string& L : layouts) {
        const Run* best = nullptr;
        for (const Run& r : runs)
          if (r.method == m && r.layout == L && r.pulse == bar::Pulse::square && !r.grew && (!best || r.l1 < best->l1)) best = &r;
        if (best)
          std::fprintf(f, "  %s with viscosity, %s: best L1 %.4f at alpha = %g, peak %.4f GPa (%+.1f %%)\n", m, L.c_str(),
                       best->l1, best->alpha, best->peak * 1e-9, (best->peak / std::abs(base.p0) - 1) * 100);
      }
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
