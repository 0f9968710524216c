// fronts — the remedies for the ringing of Fig. 4's square pulse, measured side by side on the
// bar (Eq. 13, examples/scenes/bar.hpp) at the paper's n = 501 and 150 µs: artificial viscosity
// (--viscosity α on cspm with mirrors and on sbp, α swept) and the Riemann flux between
// neighbours (riemann.hpp) with each limiter, on the characteristic variables σ ∓ ρc v and, for
// mc, on σ and v apart. Per run: the relative L1 error of σ at mid-bar against the method of
// images and the largest |σ| there (exact 1 GPa: above it is overshoot, the ringing), for the
// paper's square pulse and the smooth sin² one (a remedy that smears a smooth wave is no remedy).
// docs/findings-record.md, finding 9, reads the table.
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

struct Options {
  long n = 501, seed = 1;                                        // particles on [0, L]; seed of the jittered layouts
  std::vector<double> alphas = {0, 0.1, 0.25, 0.5, 1, 1.5, 2};  // viscosity alphas for cspm (mirrors) and sbp
  std::string layout_list = "uniform,graded,jitter0.2,jitter0.45", output = "out/fronts.csv";
  bool quick = false, progress = false;
  std::vector<ex::NamedLayout> layouts;  // layout_list's
};

Options parse(int argc, char** argv) {
  Options o;
  ex::Cli cli("fronts",
              "Fig. 4's square pulse without ringing: artificial viscosity (alpha swept) against the Riemann flux\n"
              "with each limiter, L1 and overshoot at mid-bar, square and smooth pulse.\n"
              "Usage: fronts [options]");
  cli.integer("--n", o.n, 3, 100000, "particles on [0, L]");
  cli.reals("--alphas", o.alphas, 0, 100, "viscosity alphas for cspm (mirrors) and sbp; 0: none");
  cli.text("--layouts", o.layout_list, "LIST", "comma-separated uniform, graded, jitterJ (0 < J < 0.5)");
  cli.integer("--seed", o.seed, 0, 2147483647, "seed of the jittered layouts");
  cli.flag("--quick", o.quick, "a sweep of seconds: n = 101, alphas 0,0.5,1, layouts uniform,jitter0.45 (flags given win)");
  cli.flag("--progress", o.progress, "show progress on standard error (shown anyway on a terminal for long runs)");
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  cli.parse(argc, argv);
  if (o.quick) {
    if (!ex::given(argc, argv, "--n")) o.n = 101;
    if (!ex::given(argc, argv, "--alphas")) o.alphas = {0, 0.5, 1};
    if (!ex::given(argc, argv, "--layouts")) o.layout_list = "uniform,jitter0.45";
  }
  o.layouts = ex::layouts(cli, o.layout_list, unsigned(o.seed));
  return o;
}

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
  void measure(const bar::Config& base) {  // the bar with this remedy: l1 and peak at mid-bar
    bar::Config cfg = base;
    cfg.method = method;
    cfg.pulse = pulse;
    cfg.layout = where;
    cfg.viscosity = alpha;
    if (method == "riemann") {
      cfg.limiter = limiter;
      cfg.primitive = variables == "primitive";
    }
    const bar::Result R = bar::run(cfg);
    grew = R.blew_up;
    l1 = R.blew_up ? INFINITY : R.l1;
    peak = R.blew_up ? INFINITY : R.max_probe;
  }
};

// Every layout and pulse; viscosity on cspm (mirrors) and sbp at every alpha, riemann with every
// limiter on the characteristic variables and mc on the primitive ones.
std::vector<Run> sweep(const Options& o) {
  std::vector<Run> runs;
  for (const ex::NamedLayout& L : o.layouts)
    for (bar::Pulse pulse : {bar::Pulse::square, bar::Pulse::smooth}) {
      for (const char* m : {"cspm", "sbp"})
        for (double a : o.alphas) runs.push_back({m, "", "", L.name, a, pulse, L.layout});
      for (const char* lim : {"none", "minmod", "vanleer", "mc", "superbee"})
        runs.push_back({"riemann", lim, "characteristic", L.name, 0, pulse, L.layout});
      runs.push_back({"riemann", "mc", "primitive", L.name, 0, pulse, L.layout});
    }
  return runs;
}

// The work, estimated first (riemann: about three times the others a particle-step).
void estimate_work(const std::vector<Run>& runs, const bar::Config& base, const std::string& output) {
  const double n = double(base.n);
  const std::size_t steps = ex::step_count(base.t_end, bar::time_step(base), "--n");
  double cost = 0;
  for (const Run& r : runs) cost += (r.method == "riemann" ? 3 : 1) * n * double(steps);
  const double threads = double(methods::worker_threads());
  ex::Work(cost, double(runs.size()), 10, threads * (400 * n + 40 * double(steps)))
      .ns_each(10 / threads).noting("on " + std::to_string(methods::worker_threads()) + " threads")
      .check("fronts", output);
}

// Every run, on every core (a run that grows is a result: l1 and peak inf).
void run_all(std::vector<Run>& runs, const bar::Config& base, bool progress) {
  ex::Progress shown(double(runs.size()), progress);
  methods::parallel_for(runs.size(), [&](std::size_t i) { runs[i].measure(base); },
                        [&](std::size_t k) { shown.tick(double(k)); });
  shown.tick(double(runs.size()));
}

// Per method, the square pulse's L1 and peak and the smooth pulse's L1 on each layout; then per
// method the best square-pulse L1 over the alphas and its overshoot.
void print_summary(std::FILE* f, const std::vector<Run>& runs, const Options& o, const bar::Config& base) {
  std::fprintf(f, "Fig. 4 at n = %ld over %g us: relative L1 of sigma at mid-bar (exact: images) and the largest |sigma| there\n"
               "(exact 1 GPa), square pulse and smooth; grew: the run blew up (cspm off the lattice)\n",
               o.n, base.t_end * 1e6);
  std::string head = "  method                ";
  for (const ex::NamedLayout& L : o.layouts) head += " | " + L.name + std::string(L.name.size() < 21 ? 21 - L.name.size() : 0, ' ');
  std::fprintf(f, "%s\n", head.c_str());
  std::string sub = "                        ";
  for (std::size_t k = 0; k < o.layouts.size(); ++k) sub += " |  L1 sq   peak  L1 sm ";
  std::fprintf(f, "%s\n", sub.c_str());
  const auto find = [&](const Run& like, const std::string& L, bar::Pulse P) -> const Run* {
    for (const Run& r : runs)
      if (r.label() == like.label() && r.layout == L && r.pulse == P) return &r;
    return nullptr;
  };
  for (const Run& r : runs) {
    if (r.layout != o.layouts[0].name || r.pulse != bar::Pulse::square) continue;  // one line per method
    char cell[64];
    std::snprintf(cell, sizeof cell, "  %-22s", r.label().c_str());
    std::string line = cell;
    for (const ex::NamedLayout& L : o.layouts) {
      const Run *sq = find(r, L.name, bar::Pulse::square), *sm = find(r, L.name, bar::Pulse::smooth);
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
    for (const ex::NamedLayout& L : o.layouts) {
      const Run* best = nullptr;
      for (const Run& r : runs)
        if (r.method == m && r.layout == L.name && r.pulse == bar::Pulse::square && !r.grew && (!best || r.l1 < best->l1)) best = &r;
      if (best)
        std::fprintf(f, "  %s with viscosity, %s: best L1 %.4f at alpha = %g, peak %.4f GPa (%+.1f %%)\n", m, L.name.c_str(),
                     best->l1, best->alpha, best->peak * 1e-9, (best->peak / std::abs(base.p0) - 1) * 100);
    }
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("fronts", [&] {
    // 1. Parameters.
    const Options o = parse(argc, argv);
    ex::Output out(o.output);  // opened now: a path that cannot be written fails before the work

    // 2. The runs, and the work they make.
    std::vector<Run> runs = sweep(o);
    bar::Config base;
    base.n = std::size_t(o.n);
    base.modes = 0;
    estimate_work(runs, base, o.output);

    // 3. Every run.
    run_all(runs, base, o.progress);

    // 4. The CSV.
    out.line("method,limiter,variables,alpha,layout,pulse,n,l1,peak_GPa,grew");
    for (const Run& r : runs)
      out.row({double(o.n), r.l1, r.peak * 1e-9, double(r.grew)},
              r.method + "," + r.limiter + "," + r.variables + "," + ex::fmt(r.alpha) + "," + r.layout + "," +
                  bar::pulse_name(r.pulse));
    const std::string path = out.commit();

    // 5. Summary.
    print_summary(out.report(), runs, o, base);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
