// sbp_sweep — the two summation-by-parts first derivatives of examples/operators/sbp.hpp, sbp (degree
// one) and sbp2 (exact for quadratics), on the bar of Fig. 4 (Eq. 13, examples/scenes/bar.hpp, no mirrors:
// both close their own ends) for every kernel on the uniform layout, each jitter with seeds
// 1..--seeds, and the graded layout. Why: summation by parts keeps the energy ½ Σ H_I (ρv² + σ²/E)
// on ANY layout, so no eigenvalue leaves the imaginary axis; what a rough layout can still spoil
// is the norm H (a "light" particle, H_I ≪ Δx_I, rattles as the pulse passes: docs/findings-record.md,
// finding 6), the largest frequency ω_max (the stable Δt) and the accuracy. Per layout:
//   H_I/Δx_I, smallest and largest (Δx_I the cell);
//   max_I |Σ_J D_IJ (x_J − x_I)²| / Σ_J |D_IJ (x_J − x_I)²|, the miss of D x² = 2x relative to its
//     terms: round-off for sbp2, whose constraint it is; sbp only weighs it (how far it stays);
//   the stable c·Δt/Δx of leapfrog, 2c/(ω_max Δx) (bar::stable_cfl, power iteration);
//   the relative L1 error of σ at mid-bar over the paper's 150 µs at c·Δt/Δx = 0.3, for the paper's
//     square pulse (a step: order ½ at best) and the smooth sin² one (where the order shows);
//   bounded: the square-pulse run over 20 transits L/c keeps |σ| ≤ 10|p0| (bar::run's test).
// A layout on which the operator refuses (std::invalid_argument: sbp2 without three neighbours on
// each side, a cut neighbour graph, some H_I ≤ 0) is a row marked refused, its numbers nan; the
// summary quotes the first message of each method.
// What to look at: the smallest stable c·Δt/Δx against the 0.3 the runs use (below it they grow:
// "grew", "unbnd"), how far H/dx falls at the largest jitter, and whether sbp2's smooth-pulse error
// stays low where sbp's rises with the jitter. The uniform and graded layouts do not depend on the
// seed: computed once (seed empty). The rows run on every core; the numbers do not depend on how many.
//
// Build and run:   make examples/sbp_sweep && ./examples/sbp_sweep      (minutes on 2 cores)
// Sample runs:     ./examples/sbp_sweep --quick                          (n = 101: about a second)
//                  ./examples/sbp_sweep --method sbp2 --kernel quintic --jitter 0.45,0.49 --seeds 8 -o -
//                  ./examples/sbp_sweep --quick --method sbp2 --h-ratio 1.6   (refused: h too small)
// Writes CSV:      out/sbp_sweep.csv: method,kernel,layout,jitter,seed,h_ratio,n,h_min,h_max,
//                  quad_residual,stable_cfl,l1_square,l1_smooth,bounded_20,refused (one row per
//                  method, kernel and layout uniform|jittered|graded; h_min, h_max: H_I/dx_I; l1 inf:
//                  the run grew; bounded_20, refused: 1 or 0; a refused row's numbers are nan)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>

#include "examples/scenes/bar.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "examples/support/band_width.hpp"
#include "examples/support/estimate.hpp"
#include "examples/support/parallel.hpp"
#include "examples/operators/layout.hpp"
#include "examples/operators/by_name.hpp"
#include "sph.hpp"

namespace {

const double transits = 20;  // the long run, in transits L/c

// One method, kernel and layout, and what was measured on it (nan: not measured).
struct Row {
  Row(std::string m, const sph::Kernel* k, double h, methods::Layout l) : method(std::move(m)), K(k), h_ratio(h), layout(l) {}
  std::string method;
  const sph::Kernel* K;
  double h_ratio;
  methods::Layout layout;
  double h_min = NAN, h_max = NAN, quad = NAN, cfl = NAN, l1_square = NAN, l1_smooth = NAN;
  bool bounded = false, refused = false;
  std::string why;  // the refusal's message
  const char* kind() const { return layout.graded ? "graded" : layout.jitter > 0 ? "jittered" : "uniform"; }
};

// 1. The operator on the row's layout, as bar::System builds it (no mirrors: sbp closes its ends).
void measure_operator(Row& r, const bar::Config& cfg) {
  const sph::Vec x = cfg.layout.on(0, cfg.L, cfg.n);
  const sph::Particles P(x, cfg.h_ratio * bar::spacing(cfg), cfg.kernel);
  const methods::SBP S = r.method == "sbp2" ? methods::sbp2(P) : methods::sbp(P);  // may refuse
  const sph::Operator& D = S.D;
  r.h_min = INFINITY;
  r.h_max = 0;
  r.quad = 0;
  for (std::size_t I = 0; I < P.size(); ++I) {
    r.h_min = std::min(r.h_min, S.H[I] / P.dx[I]);
    r.h_max = std::max(r.h_max, S.H[I] / P.dx[I]);
    double m2 = 0, scale = 0;  // with D·1 = 0 and D x = 1, Σ_J D_IJ (x_J − x_I)² = (D x²)_I − 2x_I
    for (std::size_t k = 0; k < D.width; ++k) {
      const double d = x[D.first[I] + k] - x[I], t = D.c[I * D.width + k] * d * d;
      m2 += t;
      scale += std::abs(t);
    }
    if (scale > 0) r.quad = std::max(r.quad, std::abs(m2) / scale);
  }
}

// 2–4. The bar: one System per pulse (the operator does not depend on it), the square one also
// for the stable step and the long run (bar::run(S, steps) marches the given steps).
void measure_bar(Row& r, bar::Config cfg, std::size_t steps, std::size_t long_steps) {
  cfg.pulse = bar::Pulse::square;
  const bar::System square(cfg);
  r.cfl = bar::stable_cfl(square);
  const bar::Result Rs = bar::run(square, steps);
  r.l1_square = Rs.blew_up ? INFINITY : Rs.l1;
  r.bounded = !bar::run(square, long_steps).blew_up;
  cfg.pulse = bar::Pulse::smooth;
  const bar::Result Rm = bar::run(bar::System(cfg), steps);
  r.l1_smooth = Rm.blew_up ? INFINITY : Rm.l1;
}

// The worst of a set of rows (refused rows are counted, not measured).
struct Worst {
  std::size_t rows = 0, refused = 0, unbounded = 0, grew = 0, slow = 0;  // slow: stable c*dt/dx < 0.3
  double h_min = INFINITY, h_max = -INFINITY, quad = -INFINITY, cfl = INFINITY, l1_square = -INFINITY,
         l1_smooth = -INFINITY;
  double h_ratio = NAN;
  std::string why;  // the first refusal's message
  void add(const Row& r, double cfl_run) {
    ++rows;
    h_ratio = r.h_ratio;
    if (r.refused) {
      if (refused++ == 0) why = r.why;
      return;
    }
    h_min = std::min(h_min, r.h_min);
    h_max = std::max(h_max, r.h_max);
    quad = std::max(quad, r.quad);
    cfl = std::min(cfl, r.cfl);
    l1_square = std::max(l1_square, r.l1_square);
    l1_smooth = std::max(l1_smooth, r.l1_smooth);
    unbounded += !r.bounded;
    grew += std::isinf(r.l1_square) || std::isinf(r.l1_smooth);
    slow += r.cfl < cfl_run;
  }
  bool measured() const { return rows > refused; }
};

struct Options {
  std::string method = "both", kernel = "all";
  long n = 501;                 // particles on [0, L], both ends included (the paper's 501)
  std::vector<double> jitters = {0, 0.1, 0.2, 0.3, 0.45, 0.49};  // [mean spacings]; 0: uniform
  long seeds = 24;              // seeds 1..seeds of each jitter > 0
  double h_ratio = 0;           // h/Δx; 0: sbp 1.2 (the paper's), sbp2 methods::sbp2_h_ratio
  bool no_graded = false, quick = false, progress = false;
  long time_build = 0;          // > 0: only time the operator's build at this many particles
  std::string output = "out/sbp_sweep.csv";
  std::vector<double> levels;   // the jitters, each once, in the order given
};

// Refusals of flag combinations and of values the flags' ranges let through. --time-build builds
// at its own N, seed 1, once per method and kernel: the sweep's size flags (given: their names)
// would be ignored, so they are refused with it.
void refuse(const ex::Cli& cli, const Options& o, const std::vector<std::string>& given) {
  if (o.time_build > 0) {
    if (o.method == "both" || o.kernel == "all") cli.error("--time-build times one --method (sbp or sbp2) with one --kernel");
    if (o.time_build < 11) cli.error("--time-build expects 0 or at least 11 particles, got '" + std::to_string(o.time_build) + "'");
    for (const std::string& flag : given)
      cli.error(flag + " is not used with --time-build (it builds at its own N particles, seed 1, one jitter)");
  }
  if (o.h_ratio > 10) cli.error("--h-ratio expects 0 (each method's own) or a number in [0.5, 10], got '" + ex::fmt(o.h_ratio, 6) + "'");
  if (o.h_ratio != 0 && o.h_ratio < 0.5)
    cli.error("--h-ratio expects 0 (each method's own) or a number in [0.5, 10], got '" + ex::fmt(o.h_ratio, 6) + "'");
}
Options parse(int argc, char** argv) {
  Options o;
  std::vector<std::string> kernels;
  for (const sph::Kernel* K : sph::kernels()) kernels.push_back(K->name);
  kernels.push_back("all");
  ex::Cli cli("sbp_sweep",
              "The summation-by-parts derivatives sbp and sbp2 on the bar of Fig. 4 over many layouts: the norm\n"
              "H/dx, exactness for quadratics, the stable c*dt/dx, the mid-bar L1 error (square and smooth\n"
              "pulse) and boundedness over 20 transits (out/sbp_sweep.csv).\n"
              "Usage: sbp_sweep [options]");
  cli.choice("--method", o.method, {"sbp", "sbp2", "both"}, "the operator: degree one, exact for quadratics, or both");
  cli.choice("--kernel", o.kernel, kernels, "smoothing kernel, or every kernel of sph::kernels()");
  cli.integer("--n", o.n, 11, 100001, "particles on [0, L], both ends included");
  cli.reals("--jitter", o.jitters, 0, 0.5,
            "jitters, each interior particle moved by up to +-X mean spacings; 0: the uniform layout, once", false, true);
  cli.integer("--seeds", o.seeds, 1, 10000, "seeds 1..N of each jitter > 0");
  cli.flag("--no-graded", o.no_graded, "leave out the graded layout (finer near both ends; once per method and kernel)");
  cli.real("--h-ratio", o.h_ratio, 0, 1e9, "h/dx in [0.5, 10], or 0: each method's own, sbp 1.2 (the paper's), sbp2 methods::sbp2_h_ratio (2.5; quintic 2)");
  cli.flag("--quick", o.quick, "a small sweep of a few seconds: n = 101, seeds 2, jitter 0,0.3,0.45 (flags given win)");
  cli.flag("--progress", o.progress, "show progress on standard error (shown anyway on a terminal for long runs)");
  cli.integer("--time-build", o.time_build, 0, 10000000,
           "N > 0: only time the build of the method (not both) at N particles on one --jitter, seed 1, "
           "at --h-ratio (0: the method's own), three times (the median, and the process's peak memory a particle)");
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  cli.parse(argc, argv);
  std::vector<std::string> given;  // the sweep's own flags, refused with --time-build
  for (const char* flag : {"--n", "--seeds", "--no-graded", "--quick"})
    if (ex::given(argc, argv, flag)) given.push_back(flag);
  refuse(cli, o, given);
  if (o.time_build > 0 && ex::given(argc, argv, "--jitter") && o.jitters.size() > 1)  // (without it: the first of the sweep's)
    cli.error("--time-build builds on one --jitter, got " + std::to_string(o.jitters.size()));
  if (o.quick && o.time_build == 0) {
    if (!ex::given(argc, argv, "--n")) o.n = 101;
    if (!ex::given(argc, argv, "--seeds")) o.seeds = 2;
    if (!ex::given(argc, argv, "--jitter")) o.jitters = {0, 0.3, 0.45};
  }
  for (double j : o.jitters)
    if (std::find(o.levels.begin(), o.levels.end(), j) == o.levels.end()) o.levels.push_back(j);
  return o;
}

// --time-build: what a long bar costs to set up (docs/speed.md: make bench runs it), estimated
// first (three builds: methods::sbp_build_cost); one CSV row, its line of summary.
void time_the_build(const Options& o, ex::Output& out) {
  const sph::Kernel& K = sph::kernel_named(o.kernel);
  const std::size_t N = std::size_t(o.time_build);
  methods::Layout layout;
  layout.jitter = o.jitters[0];
  const double ratio = o.h_ratio > 0 ? o.h_ratio : o.method == "sbp2" ? methods::sbp2_h_ratio(K) : 1.2;
  const ex::BuildCost cost = methods::sbp_build_cost(layout, N, ratio, K, o.method == "sbp2" ? 2 : 1);
  ex::Work(3, 1, 9, cost.bytes + 16 * double(N)).counted_in("builds").ns_each(0).no_progress_flag()
      .plus(3 * cost.seconds, "building " + o.method + " three times").check("sbp_sweep", o.output);
  const sph::Vec x = layout.on(0, 1, N);
  const sph::Particles P(x, ratio * sph::mean_spacing(x), K);
  std::vector<double> seconds;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const methods::SBP S = o.method == "sbp2" ? methods::sbp2(P) : methods::sbp(P);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(seconds.begin(), seconds.end());
  rusage use{};
  getrusage(RUSAGE_SELF, &use);
  const double per_particle = double(use.ru_maxrss) * 1024 / double(N), threads = double(methods::worker_threads());
  out.line("method,kernel,h_ratio,n,jitter,seed,threads,seconds,bytes_per_particle");
  out.row({ratio, double(N), layout.jitter, 1, threads, seconds[1], per_particle}, o.method + "," + K.name);
  const std::string path = out.commit();
  std::fprintf(out.report(), "%s, kernel %s, h = %g dx, %zu particles, jitter %g (seed 1): built in %.2f s (median of 3, on %g threads); "
               "peak memory %.0f B a particle (the process: the layout, the particles and the operator)\n",
               o.method.c_str(), K.name, ratio, N, layout.jitter, seconds[1], threads, per_particle);
  if (path != "-") std::fprintf(out.report(), "wrote %s\n", path.c_str());
}

// The rows: per method and kernel the uniform layout once, each jitter with each seed, graded.
std::vector<Row> sweep_rows(const Options& o) {
  std::vector<Row> rows;
  for (const std::string m : {"sbp", "sbp2"})
    for (const sph::Kernel* K : sph::kernels()) {
      if ((o.method != "both" && o.method != m) || (o.kernel != "all" && o.kernel != K->name)) continue;
      Row r(m, K, o.h_ratio > 0 ? o.h_ratio : m == "sbp2" ? methods::sbp2_h_ratio(*K) : 1.2, methods::Layout{});
      for (double j : o.levels)
        for (long s = 1; s <= (j > 0 ? o.seeds : 1); ++s) {
          r.layout.jitter = j;
          r.layout.seed = unsigned(s);
          rows.push_back(r);
        }
      r.layout = methods::Layout{};
      r.layout.graded = true;
      if (!o.no_graded) rows.push_back(r);
    }
  return rows;
}

// The work, before any row runs: per row the three runs (n × steps each, 150 µs twice and
// 20 transits once), stable_cfl's power iteration (500 × 2n × the band width, counted on
// the uniform layout: a jittered one is a little wider) and the operator's three builds
// (methods::sbp_build_cost, its CPU seconds in the same 10-ns units; counted on seed 1 of each
// layout: the seeds differ little). The rows run on every core, a row's memory on each.
void check_work(const std::vector<Row>& rows, std::size_t n, std::size_t steps, std::size_t long_steps,
                const std::string& output) {
  const double N = double(n), threads = double(methods::worker_threads());
  double cost = 0, width = 1, build_bytes = 0;
  std::map<std::string, ex::BuildCost> builds;  // by method, kernel, h and layout
  for (const Row& r : rows) {
    const double w = double(ex::band_width(methods::Layout{}, n, r.h_ratio, *r.K));
    methods::Layout first = r.layout;
    first.seed = 1;
    const std::string key = r.method + r.K->name + ex::fmt(r.h_ratio) + first.describe();
    if (!builds.count(key)) builds[key] = methods::sbp_build_cost(first, n, r.h_ratio, *r.K, r.method == "sbp2" ? 2 : 1);
    const ex::BuildCost& b = builds[key];
    cost += N * double(2 * steps + long_steps) + 500 * 2 * N * w + 3 * b.seconds * b.threads * 1e8;
    width = std::max(width, w);
    build_bytes = std::max(build_bytes, b.bytes);
  }
  const double memory = threads * (10 * ex::operator_bytes(N, 2 * width) + build_bytes + 1000 * N + 24 * double(long_steps));
  ex::Work(cost, double(rows.size()), 15, memory)
      .ns_each(10 / threads).noting("on " + ex::human_count(threads) + " threads")
      .check("sbp_sweep", output);
}

// Every row, on every core; a refusal of the operator is a result, any other error names its row.
void measure_rows(std::vector<Row>& rows, const bar::Config& base, std::size_t steps, std::size_t long_steps,
                  bool progress) {
  ex::Progress shown(double(rows.size()), progress);
  methods::parallel_for(rows.size(), [&](std::size_t i) {
    Row& r = rows[i];
    bar::Config cfg = base;
    cfg.method = r.method;
    cfg.kernel = *r.K;
    cfg.h_ratio = r.h_ratio;
    cfg.layout = r.layout;
    try {
      try {
        measure_operator(r, cfg);
      } catch (const std::invalid_argument& e) {
        r = Row(r.method, r.K, r.h_ratio, r.layout);
        r.refused = true;
        r.why = e.what();
        return;
      }
      measure_bar(r, cfg, steps, long_steps);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string(e.what()) + " [" + r.method + ", kernel " + r.K->name + ", " +
                               r.layout.describe() + ", h/dx = " + ex::fmt(r.h_ratio, 6) + "]");
    }
  }, [&](std::size_t k) { shown.tick(double(k)); });
  shown.tick(double(rows.size()));
}

// The CSV, one row per method, kernel and layout; returns the path written.
std::string write_csv(ex::Output& out, const std::vector<Row>& rows, long n) {
  out.line("method,kernel,layout,jitter,seed,h_ratio,n,h_min,h_max,quad_residual,stable_cfl,l1_square,l1_smooth,"
           "bounded_20,refused");
  for (const Row& r : rows)
    out.row({r.h_min, r.h_max, r.quad, r.cfl, r.l1_square, r.l1_smooth, r.refused ? NAN : double(r.bounded),
             double(r.refused)},
            r.method + "," + r.K->name + "," + r.kind() + "," + ex::fmt(r.layout.jitter) + "," +
                (r.layout.jitter > 0 ? std::to_string(r.layout.seed) : "") + "," + ex::fmt(r.h_ratio) + "," +
                std::to_string(n));
  return out.commit();
}

// A measured number, or "-" when every row was refused.
std::string num(const char* format, double v, bool measured) {
  char buf[32] = "-";
  if (measured) std::snprintf(buf, sizeof buf, format, v);
  return std::string(buf);
}
// One method's lines of the summary: per kernel the worst over the seeds of each layout (each
// jitter, then graded), then the worst over them all.
void print_method(std::FILE* f, const std::string& m, const std::vector<Row>& rows, const Options& o, double cfl_run,
                  int name_width) {
  Worst all;
  for (const sph::Kernel* K : sph::kernels())
    for (std::size_t level = 0; level <= o.levels.size(); ++level) {  // each jitter, then graded
      const bool graded = level == o.levels.size();
      const double j = graded ? 0 : o.levels[level];
      Worst w;
      for (const Row& r : rows)
        if (r.method == m && r.K == K && r.layout.graded == graded && r.layout.jitter == j) {
          w.add(r, cfl_run);
          all.add(r, cfl_run);
        }
      if (w.rows == 0) continue;
      const bool on = w.measured();
      std::fprintf(f, "  %-6s %-*s %5.3g %-9s %5zu %7s %7s %8s %7s %9s %9s %5zu %7zu\n", m.c_str(), name_width, K->name,
                   w.h_ratio, graded ? "graded" : j == 0 ? "uniform" : ("j=" + ex::fmt(j, 4)).c_str(), w.rows,
                   num("%.3f", w.h_min, on).c_str(), num("%.3f", w.h_max, on).c_str(), num("%.1e", w.quad, on).c_str(),
                   num("%.4f", w.cfl, on).c_str(), num("%.4f", w.l1_square, on).c_str(),
                   num("%.4f", w.l1_smooth, on).c_str(), w.unbounded, w.refused);
    }
  if (all.rows == 0) return;
  const bool on = all.measured();
  std::fprintf(f, "  %s, all %zu layouts: H/dx >= %s, stable c*dt/dx >= %s, L1 <= %s (square), %s (smooth); %zu unbounded\n"
               "    over %g transits, %zu grew at c*dt/dx = %g (%zu with a stable c*dt/dx below it), %zu refused\n",
               m.c_str(), all.rows, num("%.3f", all.h_min, on).c_str(), num("%.4f", all.cfl, on).c_str(),
               num("%.4f", all.l1_square, on).c_str(), num("%.4f", all.l1_smooth, on).c_str(), all.unbounded,
               transits, all.grew, cfl_run, all.slow, all.refused);
  if (all.refused > 0) std::fprintf(f, "    refused, e.g.: %s\n", all.why.c_str());
}

// The summary: its legend and header, then each method's lines.
void print_summary(std::FILE* f, const std::vector<Row>& rows, const Options& o, const bar::Config& base) {
  std::fprintf(f, "Summation by parts on the bar of Fig. 4, n = %ld, leapfrog, no mirrors: worst over seeds 1..%ld of each\n"
               "jitter. H/dx: H_I/dx_I; quad: max |sum_J D_IJ (x_J - x_I)^2| / sum_J |...|; cfl: stable c*dt/dx;\n"
               "L1: at mid-bar over %g us at c*dt/dx = %g (inf: grew); unbnd: grew within %g transits (square pulse)\n",
               o.n, o.seeds, base.t_end * 1e6, base.cfl, transits);
  int name_width = 12;  // the kernels' column: as wide as the longest name (a kernel added by the recipe too)
  for (const sph::Kernel* K : sph::kernels()) name_width = std::max(name_width, int(std::strlen(K->name)));
  std::fprintf(f, "  %-6s %-*s %5s %-9s %5s %7s %7s %8s %7s %9s %9s %5s %7s\n", "method", name_width, "kernel", "h/dx",
               "layout", "rows", "H/dx>=", "H/dx<=", "quad<=", "cfl>=", "L1 sq<=", "L1 sm<=", "unbnd", "refused");
  for (const std::string m : {"sbp", "sbp2"}) print_method(f, m, rows, o, base.cfl, name_width);
}
}  // namespace

int main(int argc, char** argv) {
  return ex::run("sbp_sweep", [&] {
    // 1. Parameters; --time-build times one build (after step 2) and stops there.
    const Options o = parse(argc, argv);
    // 2. Outputs: opened now, so that a path that cannot be written fails before the work.
    ex::Output out(o.output);
    if (o.time_build > 0) return time_the_build(o, out);
    // 3. The rows, per method, kernel and layout; every row's bar: the paper's 150 µs (steps)
    //    and 20 transits (long_steps) at the same Δt; the work, estimated before any row runs.
    std::vector<Row> rows = sweep_rows(o);
    bar::Config base;
    base.n = std::size_t(o.n);
    base.modes = 0;
    const double dt = bar::time_step(base), transit = base.L / bar::wave_speed(base);
    const std::size_t steps = ex::step_count(base.t_end, dt, "--n"), long_steps = ex::step_count(transits * transit, dt, "--n");
    check_work(rows, base.n, steps, long_steps, o.output);
    // 4. Run every row.
    measure_rows(rows, base, steps, long_steps, o.progress);
    // 5. Write the CSV.
    const std::string path = write_csv(out, rows, o.n);
    // 6. Summary: per method and kernel the worst over the seeds of each layout, then per method.
    print_summary(out.report(), rows, o, base);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
