// kernels — the measured kernel table: every kernel of sph::kernels() (a kernel added by
// docs/recipes.md "Add a kernel" appears here without a change) put through the same tests, one
// row each; docs/kernels.md says what each column measures and what the table says:
//   its support κ (in h) and the neighbours of an interior particle of a uniform layout at the
//   two smoothing lengths used below (h/Δx = --h-ratio for Figs. 2–3, --bar-h-ratio for the bar);
//   Figs. 2 and 3 on N = 21 (u_x of 100 sin x by Eq. 6 and Eq. 10, u_xx of (x − 0.5)⁴ by Eq. 11
//   and Eq. 12 with |∂w/∂x|): the largest |error| at the two end particles and at all the others;
//   Fig. 4's bar (cspm, mirror ends, leapfrog, n = --n, h = --bar-h-ratio): bar::stable_cfl and
//   the relative L1 error at mid-bar over the paper's 150 µs at c·Δt/Δx = 0.3 (bar::run);
//   the cost of a step: the bar's leapfrog steps on a jittered layout (every row stored at its
//   full width), in ns per particle-step and relative to the cubic spline. It varies from run to
//   run and machine to machine: it is in the CSV always, in the printed table only with --timing.
//
// Build and run:   make && ./examples/kernels
// Sample runs:     ./examples/kernels --timing
//                  ./examples/kernels --h-ratio 2 --bar-h-ratio 1.5 -o -
//                  ./examples/kernels --quick -o out/kernels_quick.csv      (bar at n = 101: a smoke test)
//                  ./examples/kernels --curves -o out/kernel_curves.csv    (w, dw/ds, d2w/ds2: the kernel plot)
// Writes CSV:      kernel,support,neighbours_fig,neighbours_bar,fig2_sph_ends,fig2_sph_inside,
//                  fig2_cspm_ends,fig2_cspm_inside,fig3_sph_ends,fig3_sph_inside,fig3_cspm_ends,
//                  fig3_cspm_inside,bar_stable_cfl,bar_l1,timed_width,ns_per_particle_step,cost_vs_cubic
//                  (one row per kernel; bar_l1 is nan when the run grew; timed_width the widest row
//                  of the timed layout; cost_vs_cubic the ratio of ns_per_particle_step to the cubic's)
#include <algorithm>
#include <chrono>
#include <memory>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "examples/scenes/bar.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "sph.hpp"
#include "examples/support/estimate.hpp"

namespace {

using sph::Vec;

struct Errors { double sph_ends = 0, sph_inside = 0, cspm_ends = 0, cspm_inside = 0; };
// The largest |estimate − exact| at the two end particles and at all the others.
void split(const Vec& estimate, const Vec& exact, double& ends, double& inside) {
  for (std::size_t I = 0; I < exact.size(); ++I) {
    double& e = (I == 0 || I + 1 == exact.size()) ? ends : inside;
    e = std::max(e, std::abs(estimate[I] - exact[I]));
  }
}
// Figs. 2 and 3 on N = 21 uniform particles: SPH and CSPM against the exact derivative.
Errors figure(const sph::Kernel& K, double h_ratio, bool second) {
  const double pi = 3.14159265358979323846;
  const Vec x = sph::uniform_layout(0, second ? 1 : pi, 21);
  const sph::Particles P(x, h_ratio * sph::mean_spacing(x), K);
  Vec u(x.size()), exact(x.size());
  for (std::size_t I = 0; I < x.size(); ++I) {
    const double r = x[I] - 0.5;
    u[I] = second ? r * r * r * r : 100 * std::sin(x[I]);         // Fig. 3 | Fig. 2
    exact[I] = second ? 12 * r * r : 100 * std::cos(x[I]);
  }
  Errors E;
  split((second ? sph::sph_dxx(P) : sph::sph_dx(P)).apply(u), exact, E.sph_ends, E.sph_inside);     // Eq. 11 | Eq. 6
  split((second ? sph::cspm_dxx(P) : sph::cspm_dx(P)).apply(u), exact, E.cspm_ends, E.cspm_inside);  // Eq. 12 | Eq. 10
  return E;
}
// Neighbours J ≠ I of the middle particle of a uniform layout that carry weight (w_IJ above
// 1e-12 w(0): a particle on the edge of the support, s = κ, has w = 0 and is not counted).
int neighbours(const sph::Kernel& K, double h_ratio) {
  const Vec x = sph::uniform_layout(0, 1, 201);
  const sph::Particles P(x, h_ratio * sph::mean_spacing(x), K);
  const std::size_t I = 100;
  const auto [first, last] = P.neighbours(I);
  int count = 0;
  for (std::size_t J = first; J < last; ++J) count += J != I && P.w(x[I], J) > 1e-12 * K.w(0, P.h);
  return count;
}
// The cost of a step: `steps` leapfrog steps of the bar on a jittered layout from a zero state,
// for every kernel in turn, 5 times over (a drift of the machine's speed then hits all kernels
// alike) after one untimed round; the median of each kernel's 5, in ns per particle-step.
std::vector<double> ns_per_particle_step(const std::vector<bar::Config>& configs, std::size_t steps) {
  std::vector<std::unique_ptr<bar::System>> systems;
  for (bar::Config cfg : configs) {
    cfg.layout.jitter = 0.25;
    cfg.layout.seed = 1;
    cfg.p0 = 0;
    systems.push_back(std::make_unique<bar::System>(cfg));
  }
  std::vector<std::vector<double>> t(systems.size());
  for (int round = 0; round <= 5; ++round)
    for (std::size_t k = 0; k < systems.size(); ++k) {
      const bar::System& S = *systems[k];
      Vec v(S.cfg.n, 0), sigma(S.cfg.n, 0);
      const auto t0 = std::chrono::steady_clock::now();
      sph::march(S.cfg.integrator, S.fields(), 0, S.dt, steps, v, sigma,
                 [](std::size_t, double, const Vec&, const Vec&) { return true; });
      if (round > 0) t[k].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  std::vector<double> ns;
  for (std::size_t k = 0; k < systems.size(); ++k) {
    std::sort(t[k].begin(), t[k].end());
    ns.push_back(t[k][2] * 1e9 / (double(steps) * double(systems[k]->cfg.n)));
  }
  return ns;
}
// The widest row of the bar's operators on that jittered layout: what each timed row pays.
std::size_t timed_width(bar::Config cfg) {
  cfg.layout.jitter = 0.25;
  cfg.layout.seed = 1;
  return bar::derivatives(cfg, cfg.layout.on(0, cfg.L, cfg.n)).first.width;
}

struct Row {
  const sph::Kernel* K;
  int nb_fig, nb_bar;
  Errors f2, f3;
  double cfl_limit, l1;
  std::size_t width;
  double ns = NAN, cost = NAN;
};

struct Options {
  long n = 501;               // the bar's particles (the paper's 501 nodes)
  double h_ratio = 1.5;       // h/Δx of Figs. 2–3 (the figures' default)
  double bar_h_ratio = 1.2;   // h/Δx of the bar (bar::Config's default)
  bool quick = false, timing = false, curves = false;
  std::string output = "out/kernels.csv";
  std::size_t timed_steps = 0;  // the bar's leapfrog steps timed per kernel (from n)
};

Options parse(int argc, char** argv) {
  Options o;
  ex::Cli cli("kernels",
              "The measured kernel table: every kernel of sph::kernels() through Figs. 2-3 (N = 21) and the\n"
              "bar of Fig. 4 (stable step, error at mid-bar, cost of a step).\n"
              "Usage: kernels [options]");
  cli.integer("--n", o.n, 11, 100001, "the bar's particles on [0, L], both ends included");
  cli.real("--h-ratio", o.h_ratio, 0.5, 10, "smoothing length h / dx of Figs. 2-3", true);
  cli.real("--bar-h-ratio", o.bar_h_ratio, 0.5, 10, "smoothing length h / dx of the bar", true);
  cli.flag("--quick", o.quick, "small and fast (a smoke test): the bar at n = 101 at most, shorter timings");
  cli.flag("--timing", o.timing, "also print the cost per step (it varies from run to run; the CSV has it always)");
  cli.flag("--curves", o.curves, "instead of the table, write the kernels themselves: kernel,s,w,dw_ds,d2w_ds2 at h = 1 "
           "(1D), 301 points from s = 0 to each support (the kernel plot of make plots)");
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  cli.parse(argc, argv);
  if (o.quick) o.n = std::min(o.n, 101L);
  o.timed_steps = std::max<std::size_t>(20, std::size_t((o.quick ? 2e5 : 2e6) / double(o.n)));
  return o;
}
// --curves: w, dw/ds and d²w/ds² of every kernel (Eq. 4 and the others, 1D, h = 1).
void write_curves(ex::Output& out) {
  out.line("kernel,s,w,dw_ds,d2w_ds2");
  for (const sph::Kernel* K : sph::kernels())
    for (int k = 0; k <= 300; ++k) {
      const double s_k = K->support * k / 300;
      out.row({s_k, K->w(s_k, 1), K->dw_ds(s_k, 1), K->d2w_ds2(s_k, 1)}, K->name);
    }
  const std::string path = out.commit();
  if (path != "-") std::fprintf(out.report(), "wrote %s\n", path.c_str());
}
// The work: per kernel, the bar's run (steps × n), the power iteration (500 × 2n), and the
// timings (6 rounds × timed_steps × n, jittered: wider rows than a uniform layout's).
void check_work(const Options& o, const bar::Config& base) {
  const std::size_t steps = ex::step_count(base.t_end, bar::time_step(base), "--n");
  const double kernels = double(sph::kernels().size()), N = double(o.n);
  const double cost = kernels * N * (double(steps) + 1000 + 10 * double(o.timed_steps));
  const double memory = N * 400 + double(steps) * 32;  // operators, state; the history at the probe
  ex::Work(cost, kernels + 1, 16, memory).no_progress_flag().check("kernels", o.output);
}
// Every kernel through Figs. 2–3 and the bar; then the cost of a step of each, timed together,
// and relative to the cubic's.
std::vector<Row> measure(const Options& o, const bar::Config& base) {
  std::vector<Row> rows;
  std::vector<bar::Config> configs;
  for (const sph::Kernel* K : sph::kernels()) {
    Row r{K, neighbours(*K, o.h_ratio), neighbours(*K, o.bar_h_ratio), figure(*K, o.h_ratio, false),
          figure(*K, o.h_ratio, true), 0, NAN, 0};
    bar::Config cfg = base;
    cfg.kernel = *K;
    try {  // the bar's h is --bar-h-ratio's, not --h-ratio's: an error about it names that flag
      r.cfl_limit = bar::stable_cfl(cfg);
      const bar::Result R = bar::run(cfg);
      if (!R.blew_up) r.l1 = R.l1;
      r.width = timed_width(cfg);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      throw std::invalid_argument(what + (what.find("larger h") != std::string::npos ? " (h is set by --bar-h-ratio)" : ""));
    }
    rows.push_back(r);
    configs.push_back(cfg);
  }
  const std::vector<double> ns = ns_per_particle_step(configs, o.timed_steps);
  for (std::size_t k = 0; k < rows.size(); ++k) rows[k].ns = ns[k];
  const auto cubic = std::find_if(rows.begin(), rows.end(), [](const Row& r) { return std::string(r.K->name) == "cubic"; });
  for (Row& r : rows) r.cost = r.ns / (cubic == rows.end() ? rows.front().ns : cubic->ns);
  return rows;
}
std::string write_csv(ex::Output& out, const std::vector<Row>& rows) {  // returns the path written
  out.line("kernel,support,neighbours_fig,neighbours_bar,fig2_sph_ends,fig2_sph_inside,fig2_cspm_ends,fig2_cspm_inside,"
           "fig3_sph_ends,fig3_sph_inside,fig3_cspm_ends,fig3_cspm_inside,bar_stable_cfl,bar_l1,timed_width,"
           "ns_per_particle_step,cost_vs_cubic");
  for (const Row& r : rows)
    out.row({r.K->support, double(r.nb_fig), double(r.nb_bar), r.f2.sph_ends, r.f2.sph_inside, r.f2.cspm_ends,
             r.f2.cspm_inside, r.f3.sph_ends, r.f3.sph_inside, r.f3.cspm_ends, r.f3.cspm_inside, r.cfl_limit, r.l1, double(r.width), r.ns,
             r.cost}, r.K->name);
  return out.commit();
}
// The tables: neighbours, Figs. 2 and 3, the bar (and with --timing the cost of a step).
void print_tables(std::FILE* o, const std::vector<Row>& rows, const Options& opt, const bar::Config& base) {
  std::fprintf(o, "kernels: every kernel of sph::kernels(), measured the same way (columns: docs/kernels.md)\n");
  std::fprintf(o, "%-14s %8s %12s %12s\n", "kernel", "support", "neighbours", "neighbours");
  std::fprintf(o, "%-14s %8s %12s %12s\n", "", "[h]", ("h = " + ex::fmt(opt.h_ratio, 4) + " dx").c_str(),
               ("h = " + ex::fmt(opt.bar_h_ratio, 4) + " dx").c_str());
  for (const Row& r : rows) std::fprintf(o, "%-14s %8g %12d %12d\n", r.K->name, r.K->support, r.nb_fig, r.nb_bar);
  const auto table = [&](const char* title, Errors Row::*f) {
    std::fprintf(o, "\n%s, N = 21, h = %g dx\n  largest |error| at the two end particles and inside\n", title, opt.h_ratio);
    std::fprintf(o, "%-14s %12s %12s %12s %12s\n", "kernel", "SPH ends", "SPH inside", "CSPM ends", "CSPM inside");
    for (const Row& r : rows) {
      const Errors& e = r.*f;
      std::fprintf(o, "%-14s %12.4g %12.4g %12.4g %12.4g\n", r.K->name, e.sph_ends, e.sph_inside, e.cspm_ends, e.cspm_inside);
    }
  };
  table("Fig. 2: u_x of 100 sin x on [0, pi] (SPH Eq. 6, CSPM Eq. 10)", &Row::f2);
  table("Fig. 3: u_xx of (x - 0.5)^4 on [0, 1] (SPH Eq. 11, CSPM Eq. 12 with |dw/dx|)", &Row::f3);
  std::fprintf(o, "\nFig. 4's bar: n = %ld, h = %g dx, cspm, mirror ends, leapfrog\n"
               "  relative L1 error of the stress at mid-bar over %g us at c*dt/dx = %g\n", opt.n, opt.bar_h_ratio,
               base.t_end * 1e6, base.cfl);
  std::fprintf(o, "%-14s %16s %14s", "kernel", "stable c*dt/dx", "relative L1");
  if (opt.timing) std::fprintf(o, " %12s %16s %12s", "timed width", "ns/particle-step", "cost/cubic");
  std::fprintf(o, "\n");
  for (const Row& r : rows) {
    std::fprintf(o, "%-14s %16.4f %14s", r.K->name, r.cfl_limit, std::isnan(r.l1) ? "grew" : ex::fmt(r.l1, 4).c_str());
    if (opt.timing) std::fprintf(o, " %12zu %16.3g %12.2f", r.width, r.ns, r.cost);
    std::fprintf(o, "\n");
  }
  if (opt.timing)
    std::fprintf(o, "(cost: %zu leapfrog steps on a jittered layout whose widest row has `timed width` coefficients, the\n"
                    " kernels in turn, median of 5 rounds, this run on this machine)\n", opt.timed_steps);
}
}  // namespace

int main(int argc, char** argv) {
  return ex::run("kernels", [&] {
    // 1. Parameters.
    const Options o = parse(argc, argv);
    // 2. Outputs: opened now, so that a path that cannot be written fails before the work.
    ex::Output out(o.output);
    if (o.curves) { write_curves(out); return; }  // --curves: the kernels themselves, no table
    // 3. The bar of every kernel, and the work, estimated before any of it runs.
    bar::Config base;
    base.n = std::size_t(o.n);
    base.h_ratio = o.bar_h_ratio;
    base.modes = 0;
    check_work(o, base);
    // 4. Measure every kernel.
    const std::vector<Row> rows = measure(o, base);
    // 5. Write one row per kernel.
    const std::string path = write_csv(out, rows);
    // 6. Summary: the tables.
    print_tables(out.report(), rows, o, base);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
