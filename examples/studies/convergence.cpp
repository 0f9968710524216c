// convergence — observed orders of accuracy under refinement, in the manner of deal.II's
// step-7 results tables: for each estimate, the error at each N, the ratio to the previous
// level and the observed order log2(ratio) (N − 1 doubles from level to level).
//
// Estimates of Figs. 2–3 at the particles, with h = h_ratio · Δx shrinking with Δx:
//   Fig. 2, u = 100 sin x on [0, π]:  Eq. 6 (sph), Eq. 10 (cspm), the summation-by-parts operator
//                                     (sbp, methods::sbp_dx: no mirrors, no virtual points), the one
//                                     exact for quadratics (sbp2, at its own h = 2.5 Δx; and sbp2_uncapped,
//                                     without the cap on its third moments, whose largest error jumps:
//                                     docs/findings-record.md, finding 8), MSPH, Eq. 10 with virtual points;
//   Fig. 3, u = (x − 0.5)⁴ on [0, 1]: Eq. 11 (sph), Eq. 12 with |∂w/∂x| (cspm, the paper's) and
//                                     with w (cspm_kernel), MSPH, Eq. 12 with virtual points.
// Two regions are reported apart, the largest error of each: "ends" (the two end particles) and
// "interior" (particles k … N − 1 − k, k = ⌈κh/Δx⌉ for a kernel of support κ: on a uniform layout
// those whose support does not reach an end; by index, so that both ends lose the same count);
// "interior_rms" and "interior_p99" are the root mean square and the 99th percentile over the
// same particles (and seeds): on a jittered layout the largest error is one particle's and its
// order jumps with the draw, and these show the order under that noise (docs/findings-record.md,
// finding 8). Taylor's argument predicts the orders: 2 in the interior for all on a uniform
// layout (the symmetric sums cancel the odd terms); at the ends, Eq. 10 keeps ½u_xx Σ r²W / Σ r W
// = O(h) (order 1; for 100 sin x, u_xx = 0 at both ends and that term vanishes), Eq. 12 is 0 or
// O(1) (order 0), SPH's truncated kernel loses a fixed fraction (order 0), MSPH keeps O(h) for
// u_xx and O(h²) for u_x; sbp is exact for linears at every particle, ends included, and centred
// inside.
//
// The scenes of Figs. 4–5, with their default parameters and N − 1 doubling:
//   Fig. 4 (bar, from N = 51): Eq. 10 with mirror ends (cspm_ghost), the two
//     summation-by-parts operators, which close their own ends (sbp, and sbp2 at h = 2.5 Δx,
//     fig4_stress_wave --method sbp|sbp2), and the Riemann flux (riemann: the mc limiter;
//     riemann_superbee; riemann_first, no reconstruction: --method riemann --limiter ...), for
//     the paper's square pulse (fig4) and the smooth one (fig4s, --pulse smooth): "probe", the
//     relative L1 error of σ at mid-bar over the whole history (the figure's measure), and at the
//     last time the relative L1 error of σ over the particles within the support of an end
//     ("near_ends") and over the rest ("interior"). On the square pulse no method reaches order 1
//     (½ without dissipation, about ⅔ with a limiter, up to 1 with superbee, which loses order on
//     the smooth pulse: docs/findings.md, finding 9); on the smooth one sbp2 converges at about
//     order 2 even on a jittered layout.
//   Fig. 5 (rod, from N = 11, both cases, ghost and paper ends, and sbp and sbp2 applied twice,
//     fig5_heat --method sbp|sbp2): the largest |T − T_exact| at t = 2 ms near the ends (within the
//     support) and in the interior, marched with heun (--rod-integrator: forward Euler's O(Δt)
//     error, Δt ∝ Δx², is about 1e-5 at n = 161, as large as sbp2's error in space). Expect 2,
//     except the paper's one-sided insulated end: order 1 (Eq. 10's O(h) slope error, times
//     Eq. 12's O(1/h), is an O(1) error in T_xx next to an end where nothing pins T; finding 5).
// --kernel and the layout flags (--graded, --jitter/--seed) apply to every study: each level
// places its N particles with that layout (a jittered layout is drawn anew at each N from the
// same seed). On a jittered layout the odd terms no longer cancel inside either: expect order 1
// for the first derivatives and MSPH's second, and order 0 for Eq. 12 (Eq. 10's O(h) slope
// error times Eq. 12's Σ r S / ½ Σ r² S = O(1/h)). There Eq. 10 also loses summation by parts,
// so the bar with cspm grows without bound once N is large enough: its errors are written as
// inf (the CSV keeps its shape; ratio and order nan) and its line in the summary says from
// which N it grew; sbp keeps summation by parts on any layout and stays bounded.
//
// Sample runs:  ./examples/convergence
//               ./examples/convergence --h-ratio 2 --levels 7 -o out/convergence.csv
//               ./examples/convergence --kernel quintic --graded --scene-levels 0
// Writes CSV:   figure,method,region,n,h_ratio,error,ratio,order (h_ratio 0: the scene's default)
// The measured table is in docs/results.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>

#include "examples/scenes/bar.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "examples/support/band_width.hpp"
#include "examples/support/estimate.hpp"
#include "examples/figures/at_particles.hpp"
#include "examples/support/parallel.hpp"
#include "examples/scenes/rod.hpp"
#include "sph.hpp"
#include "examples/operators/by_name.hpp"
#include "examples/operators/layout.hpp"

namespace {

struct Estimate {
  std::string figure, method;
  // the estimate at the particles P (their layout, h and kernel)
  std::function<sph::Vec(const sph::Particles& P)> at;
  std::function<double(double)> exact;
  bool own_h = false;  // built at its own h (sbp2: methods::sbp2_h_ratio), not the study's --h-ratio
};

const double pi = 3.14159265358979323846;

std::vector<Estimate> estimates() {
  const auto u2 = [](double x) { return 100 * std::sin(x); };
  const auto u2_x = [](double x) { return 100 * std::cos(x); };
  const auto u3 = [](double x) { return std::pow(x - 0.5, 4); };
  const auto u3_xx = [](double x) { return 12 * (x - 0.5) * (x - 0.5); };
  auto sample = [](const sph::Vec& x, const std::function<double(double)>& u) {
    sph::Vec v;
    for (double xj : x) v.push_back(u(xj));
    return v;
  };
  auto plain = [=](std::function<double(double)> u, sph::Builder op) {
    return [=](const sph::Particles& P) { return op(P).apply(sample(P.x, u)); };
  };
  auto virt = [=](std::function<double(double)> u, sph::Builder op) {
    return [=](const sph::Particles& P) {  // enough virtual points to cover the support beyond each end
      const std::size_t N = P.size();
      const double spacing = std::min(P.x[1] - P.x[0], P.x[N - 1] - P.x[N - 2]);
      return ex::at_virtual(P.x, P.h, P.K, std::size_t(std::ceil(P.support() / spacing)), u, op);
    };
  };
  const auto cspm_abs = [](const sph::Particles& P) { return sph::cspm_dxx(P, sph::Weight::absgrad); };
  const auto cspm_ker = [](const sph::Particles& P) { return sph::cspm_dxx(P, sph::Weight::kernel); };
  const auto sbp2_uncapped = [](const sph::Particles& P) {  // sbp2 without step 2b: the tail it cuts
    methods::Weights2 mu;
    mu.cap = 0;
    return methods::sbp2(P, mu).D;
  };
  const auto msph_x = [](const sph::Particles& P) { return sph::msph_dx_dxx(P).first; };
  const auto msph_xx = [](const sph::Particles& P) { return sph::msph_dx_dxx(P).second; };
  return {
      {"fig2", "sph", plain(u2, sph::sph_dx), u2_x},
      {"fig2", "cspm", plain(u2, sph::cspm_dx), u2_x},
      {"fig2", "sbp", plain(u2, methods::sbp_dx), u2_x},
      {"fig2", "sbp2", plain(u2, methods::sbp2_dx), u2_x, true},
      {"fig2", "sbp2_uncapped", plain(u2, sbp2_uncapped), u2_x, true},
      {"fig2", "msph", plain(u2, msph_x), u2_x},
      {"fig2", "cspm_virtual", virt(u2, sph::cspm_dx), u2_x},
      {"fig3", "sph", plain(u3, sph::sph_dxx), u3_xx},
      {"fig3", "cspm", plain(u3, cspm_abs), u3_xx},
      {"fig3", "cspm_kernel", plain(u3, cspm_ker), u3_xx},
      {"fig3", "msph", plain(u3, msph_xx), u3_xx},
      {"fig3", "cspm_virtual", virt(u3, cspm_abs), u3_xx},
  };
}

// What every study shares: the kernel and where the particles sit.
struct Setup {
  sph::Kernel kernel = sph::cubic;
  methods::Layout layout;
  long seeds = 1;  // Figs. 2–3 on a jittered layout: the worst over seeds seed … seed + seeds − 1
  sph::Integrator rod_integrator = sph::Integrator::heun;  // Fig. 5's march (--rod-integrator)
};

// The errors of one run, by region.
using Errors = std::vector<std::pair<std::string, double>>;

// Figs. 2–3: the largest error at the two end particles and in the interior (the banner), and
// the interior's root mean square.
Errors estimate_errors(const Estimate& est, std::size_t n, double h_ratio, const Setup& setup) {
  const double a = 0, b = est.figure == "fig2" ? pi : 1;
  double ends = 0, interior = NAN;  // nan: no particle is that far from both ends (a wide support, small N)
  double squares = 0, count = 0;
  std::vector<double> inside;  // every interior error, for the 99th percentile
  const std::size_t k = std::size_t(std::ceil(setup.kernel.support * h_ratio - 1e-9));  // interior: k … n − 1 − k
  methods::Layout layout = setup.layout;
  for (long s = 0; s < (layout.jitter > 0 ? setup.seeds : 1); ++s, ++layout.seed) {
    const sph::Vec x = layout.on(a, b, n);
    const sph::Particles P(x, h_ratio * sph::mean_spacing(x), setup.kernel);
    const sph::Vec got = est.at(P);
    for (std::size_t I = 0; I < n; ++I) {
      const double e = std::abs(got[I] - est.exact(x[I]));
      if (I == 0 || I == n - 1) ends = std::max(ends, e);
      if (I >= k && I + k < n) {
        interior = std::isnan(interior) ? e : std::max(interior, e);
        squares += e * e;
        ++count;
        inside.push_back(e);
      }
    }
  }
  double p99 = NAN;  // the error that 99 % of the interior particles (over the seeds) stay within
  if (!inside.empty()) {
    const auto at = inside.begin() + long(std::floor(0.99 * double(inside.size() - 1)));
    std::nth_element(inside.begin(), at, inside.end());
    p99 = *at;
  }
  return {{"ends", ends}, {"interior", interior}, {"interior_rms", count > 0 ? std::sqrt(squares / count) : NAN},
          {"interior_p99", p99}};
}

// Fig. 4: the bar with its defaults at n particles, σ_,x and v_,x by method (mirror ends for
// cspm; sbp and sbp2 close their own), the paper's square pulse or the smooth one.
Errors bar_errors(std::size_t n, const std::string& method, bar::Pulse pulse, const Setup& setup) {
  bar::Config cfg;
  cfg.n = n;
  cfg.modes = 0;
  cfg.snapshots = {cfg.t_end};
  cfg.pulse = pulse;
  cfg.kernel = setup.kernel;
  cfg.layout = setup.layout;
  cfg.method = method;
  if (method == "sbp2") cfg.h_ratio = methods::sbp2_h_ratio(cfg.kernel);
  if (method.rfind("riemann", 0) == 0) {  // riemann (mc), riemann_superbee, riemann_first (no reconstruction)
    cfg.method = "riemann";
    if (method == "riemann_first") cfg.limiter = "none";
    else if (method != "riemann") cfg.limiter = method.substr(8);
  }
  const bar::Result R = bar::run(cfg);
  if (R.blew_up || R.snapshots.empty()) return {{"probe", INFINITY}, {"near_ends", INFINITY}, {"interior", INFINITY}};
  const bar::Snapshot& S = R.snapshots.back();
  const double support = cfg.kernel.support * cfg.h_ratio * bar::spacing(cfg);
  double near = 0, inner = 0, norm = 0;
  for (std::size_t I = 0; I < n; ++I) {
    const double exact = bar::sigma_images(cfg, R.x[I], S.t), e = std::abs(S.sigma[I] - exact);
    norm += std::abs(exact);
    (R.x[I] < support || cfg.L - R.x[I] < support ? near : inner) += e;
  }
  return {{"probe", R.l1}, {"near_ends", near / norm}, {"interior", inner / norm}};
}

// Fig. 5's rod at n particles, with the studies' kernel, layout and march.
rod::Config rod_config(std::size_t n, rod::Case ends, rod::Boundary boundary, const Setup& setup, const std::string& method) {
  rod::Config cfg;
  cfg.n = n;
  cfg.ends = ends;
  cfg.boundary = boundary;
  cfg.times = {2e-3};
  cfg.method = method;
  cfg.kernel = setup.kernel;
  cfg.layout = setup.layout;
  cfg.integrator = setup.rod_integrator;
  if (cfg.method == "sbp2") cfg.h_ratio = methods::sbp2_h_ratio(cfg.kernel);
  return cfg;
}

// Fig. 5: the rod at n particles, largest error at t = 2 ms near the ends and inside.
// On a jittered layout, the worst over the seeds (as Figs. 2–3).
Errors rod_errors(std::size_t n, rod::Case ends, rod::Boundary boundary, const Setup& setup, const char* method) {
  const rod::Config cfg = rod_config(n, ends, boundary, setup, method);
  // The draws on every core (methods::parallel_for), each its own run; their largest errors are
  // then taken in order, so the result does not depend on which thread ran which draw.
  const std::size_t draws = std::size_t(cfg.layout.jitter > 0 ? setup.seeds : 1);
  std::vector<double> near(draws, 0), inner(draws, NAN);  // nan: no particle is that far from both ends
  std::vector<char> grew(draws, 0);
  methods::parallel_for(draws, [&](std::size_t s) {
    rod::Config c = cfg;
    c.layout.seed = cfg.layout.seed + unsigned(s);
    const rod::Result R = rod::run(c);
    if (R.blew_up) return void(grew[s] = 1);
    const rod::Profile& P = R.profiles.back();
    const double support = c.kernel.support * c.h_ratio * rod::spacing(c);
    for (std::size_t I = 0; I < n; ++I) {
      const double e = std::abs(P.T[I] - P.T_exact[I]);
      double& m = R.x[I] < support || c.L - R.x[I] < support ? near[s] : inner[s];
      m = std::isnan(m) ? e : std::max(m, e);
    }
  });
  double worst_near = 0, worst_inner = NAN;
  for (std::size_t s = 0; s < draws; ++s) {
    if (grew[s]) return {{"near_ends", INFINITY}, {"interior", INFINITY}};
    worst_near = std::max(worst_near, near[s]);
    if (!std::isnan(inner[s])) worst_inner = std::isnan(worst_inner) ? inner[s] : std::max(worst_inner, inner[s]);
  }
  return {{"near_ends", worst_near}, {"interior", worst_inner}};
}

struct Options {
  double h_ratio = 1.5;   // h / Δx, the same at every level
  long n0 = 11;           // particles at the coarsest level (N − 1 doubles per level)
  long levels = 6;        // number of refinement levels
  long scene_levels = 5;  // at most this many (and --levels) for the scenes of Figs. 4–5 (their cost grows fast; 0: skip them)
  std::vector<std::string> figures;  // the studies to run (--figures)
  Setup setup;            // --kernel, --graded, --jitter/--seed (cubic, uniform), --seeds, --rod-integrator
  bool progress = false;
  std::string output = "out/convergence.csv";
};

// --figures: a comma-separated list of the studies' names.
std::vector<std::string> figures_named(const ex::Cli& cli, const std::string& list) {
  std::vector<std::string> figures;
  if (!ex::Cli::list_items(list, figures) || figures.empty())
    cli.error("--figures expects a comma-separated list without empty items, got '" + list + "'");
  for (const std::string& f : figures)
    if (f != "fig2" && f != "fig3" && f != "fig4" && f != "fig4s" && f != "fig5a" && f != "fig5b")
      cli.error("--figures: '" + f + "' is not a study: fig2, fig3, fig4, fig4s, fig5a or fig5b");
  return figures;
}
Options parse(int argc, char** argv) {
  Options o;
  ex::EstimateFlags est;  // --kernel, --graded, --jitter, --seed (cubic, uniform)
  ex::Cli cli("convergence",
              "Observed orders of the estimates of Figs. 2-3 and of the scenes of Figs. 4-5 under refinement\n"
              "(ends and interior apart).\n"
              "Usage: convergence [options]");
  cli.real("--h-ratio", o.h_ratio, 0, 1000, "smoothing length h as a multiple of the spacing (Figs. 2-3)", true);
  cli.integer("--n0", o.n0, 3, 100000, "particles at the coarsest level (Figs. 2-3)");
  cli.integer("--levels", o.levels, 2, 14, "refinement levels");
  cli.integer("--scene-levels", o.scene_levels, 0, 8, "refinement levels for the scenes of Figs. 4-5 (0: skip them)");
  est.add(cli);
  cli.integer("--seeds", o.setup.seeds, 1, 10000,
              "Figs. 2-3 and the rod on a jittered layout: the largest error over seeds --seed ... --seed + N - 1 "
              "at each N (one draw's worst particle makes single-layout orders jump; the bar takes --seed only)");
  std::string figure_list = "fig2,fig3,fig4,fig4s,fig5a,fig5b";
  cli.text("--figures", figure_list, "LIST",
           "the studies to run, comma-separated: fig2, fig3 (the estimates), fig4, fig4s (the bar, square and smooth "
           "pulse), fig5a, fig5b (the rod, both ends hot and insulated)");
  std::string rod_integrator = "heun";
  cli.choice("--rod-integrator", rod_integrator, {"heun", "euler"},
             "Fig. 5's time update: heun (second order in time, so that the orders are those of space) or "
             "euler (fig5_heat's default: its O(dt) error is about 1e-5 at n = 161, as large as sbp2's in space)");
  cli.flag("--progress", o.progress, "show progress on standard error (shown anyway on a terminal for long runs)");
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  cli.parse(argc, argv);
  o.figures = figures_named(cli, figure_list);
  if (ex::given(argc, argv, "--scene-levels") && o.scene_levels > o.levels)
    cli.error("--scene-levels " + std::to_string(o.scene_levels) + " is more than --levels " + std::to_string(o.levels) +
              ": the scenes refine over at most --levels levels; raise --levels or lower --scene-levels");
  o.scene_levels = std::min(o.levels, o.scene_levels);  // (the default 5 under a smaller --levels)
  const auto wants = [&](const char* f) { return std::find(o.figures.begin(), o.figures.end(), f) != o.figures.end(); };
  if (o.n0 < 5 && (wants("fig2") || wants("fig3")))
    cli.error("--n0 " + std::to_string(o.n0) + ": sbp2, one of the estimates of fig2 and fig3, needs at least 5 particles "
              "(three neighbours on each side of the middle one); use --n0 5 or more");
  o.setup.kernel = est.K();
  o.setup.layout = est.layout(cli);
  o.setup.rod_integrator = rod_integrator == "euler" ? sph::Integrator::euler : sph::Integrator::heun;
  return o;
}

// A study: an estimate of Figs. 2–3 or a scene of Figs. 4–5, with its errors by region at each
// N. N − 1 doubles per level; every study has at least one level.
struct Study {
  std::string figure, method;
  std::size_t n0;
  long levels;
  double h_ratio;  // written to the CSV; 0 for a scene: its own default
  std::function<Errors(std::size_t)> errors;
  // The work of one level at n, in kernel sums or particle-steps (about 10 ns each), said
  // before any level runs (ex::Work) and counted off as they finish (ex::Progress).
  std::function<double(std::size_t)> cost;
  double bytes = 0;  // the most one level holds at the finest n beyond its operators (sbp's construction)
};
std::size_t level_n(std::size_t first, long level) { return (first - 1) * (std::size_t(1) << level) + 1; }  // N − 1 doubling

// The scenes of Figs. 4–5: the bar from N = 51 and the rod from N = 11, over sl levels.
void add_scene_studies(std::vector<Study>& studies, const Setup& setup, long sl) {
  using rod::Boundary, rod::Case;
  // The scenes: particles × steps (the bar's two fields, twice), steps from the scene's own Δt
  // (the rod's from the Gershgorin bound of κ D2: an upper bound), plus ρ's 500 iterations.
  const auto rod_cost = [setup](Case ends, Boundary boundary) {
    return [setup, ends, boundary](std::size_t n) {
      const rod::Config cfg = rod_config(n, ends, boundary, setup, "cspm");  // (cspm's step: sbp2's is about as long)
      const double steps = std::ceil(cfg.times.back() / (cfg.dt_factor * rod::dt_safe(rod::System(cfg))));
      const double seeds = setup.layout.jitter > 0 ? double(setup.seeds) : 1;
      return seeds * double(n) * ((setup.rod_integrator == sph::Integrator::heun ? 2 : 1) * steps + 500);
    };
  };
  const auto bar_cost = [](std::size_t n) {
    bar::Config cfg;
    cfg.n = n;
    return 2 * double(n) * (double(bar::steps_to(cfg)) + 1000);
  };
  const auto rod_study = [&](const char* name, Case ends, Boundary boundary, const char* method) {
    studies.push_back({ends == Case::both_hot ? "fig5a" : "fig5b", name, 11, sl,
                       std::string(method) == "sbp2" ? methods::sbp2_h_ratio(setup.kernel) : 0,
                       [ends, boundary, setup, method](std::size_t n) { return rod_errors(n, ends, boundary, setup, method); },
                       rod_cost(ends, boundary)});
  };
  // fig4: the paper's square pulse; fig4s: the smooth one (fig4_stress_wave --pulse smooth).
  for (bar::Pulse pulse : {bar::Pulse::square, bar::Pulse::smooth})
    for (const char* method : {"cspm", "sbp", "sbp2", "riemann", "riemann_superbee", "riemann_first"})
      studies.push_back({pulse == bar::Pulse::square ? "fig4" : "fig4s",
                         std::string(method) == "cspm" ? "cspm_ghost" : method, 51, sl,
                         std::string(method) == "sbp2" ? methods::sbp2_h_ratio(setup.kernel) : 0,
                         [setup, method, pulse](std::size_t n) { return bar_errors(n, method, pulse, setup); },
                         [bar_cost, method](std::size_t n) {  // riemann: about three cspm steps a step
                           return (std::string(method).rfind("riemann", 0) == 0 ? 3 : 1) * bar_cost(n);
                         }});
  for (Case ends : {Case::both_hot, Case::insulated}) {  // fig5a, then fig5b
    rod_study("cspm_ghost", ends, Boundary::ghost, "cspm");
    rod_study("cspm_paper", ends, Boundary::paper, "cspm");
    rod_study("sbp", ends, Boundary::ghost, "sbp");    // sbp twice, its own ends
    rod_study("sbp2", ends, Boundary::ghost, "sbp2");  // sbp2 twice, damped
    rod_study("fd", ends, Boundary::ghost, "fd");      // the mesh method, for reference
  }
}

// Every study that --figures names. Figs. 2–3: an operator of band width W built and applied
// per estimate, about 4 n (W + 20) kernel sums (MSPH twice that); sbp's and sbp2's construction
// as methods::sbp_build_cost counts it (its seconds in the same 10-ns units; it grows as
// (h/Δx)³ a particle, the whole cost of a large --h-ratio).
std::vector<Study> plan_studies(const Options& o, double W) {
  const Setup& setup = o.setup;
  std::vector<Study> studies;
  for (const Estimate& e : estimates()) {
    const double h = e.own_h ? methods::sbp2_h_ratio(setup.kernel) : o.h_ratio;
    const double We = e.own_h ? 2 * setup.kernel.support * h + 3 : W;  // its own band width
    const int degree = e.method == "sbp" ? 1 : e.method.compare(0, 4, "sbp2") == 0 ? 2 : 0;  // 0: not built by sbp.cpp
    const auto build = [degree, h, setup](std::size_t n) {
      return degree ? methods::sbp_build_cost(setup.layout, n, h, setup.kernel, degree) : ex::BuildCost{};
    };
    studies.push_back({e.figure, e.method, std::size_t(o.n0), o.levels, h,
                       [e, h, setup](std::size_t n) { return estimate_errors(e, n, h, setup); },
                       [We, setup, build, twice = e.method == "msph" || e.method == "sbp" || e.own_h](std::size_t n) {
                         return ((twice ? 8 : 4) * double(n) * (We + 20) + build(n).seconds * 1e8) * double(setup.seeds);
                       },
                       build(level_n(std::size_t(o.n0), o.levels - 1)).bytes});
  }
  if (o.scene_levels > 0) add_scene_studies(studies, setup, o.scene_levels);
  studies.erase(std::remove_if(studies.begin(), studies.end(),
                               [&](const Study& st) {
                                 return std::find(o.figures.begin(), o.figures.end(), st.figure) == o.figures.end();
                               }),
                studies.end());
  return studies;
}

// The work, estimated before the first level: the sum of every level's cost; the CSV's rows
// (one per study, region and level); the memory of the finest level of Figs. 2–3, where MSPH
// holds four operators of n rows at once (its pair, returned by copy) or sbp's construction more
// (Study::bytes), N − 1 doubling from --n0 up to (n0 − 1)·2^(levels − 1) + 1. Returns the cost of every level, in the order they run.
std::vector<double> check_work(const Options& o, const std::vector<Study>& studies, double W) {
  std::vector<double> costs;
  double total = 0, csv_rows = 0;
  for (const Study& st : studies)
    for (long level = 0; level < st.levels; ++level) {
      costs.push_back(st.cost(level_n(st.n0, level)));
      total += costs.back();
      csv_rows += st.figure.compare(0, 4, "fig4") == 0 ? 3 : 2;
    }
  const double finest = double(level_n(std::size_t(o.n0), o.levels - 1));
  double held = 4 * ex::operator_bytes(finest, W);
  for (const Study& st : studies) held = std::max(held, st.bytes);
  ex::Work(total, csv_rows, 8, held + 100 * finest)
      .counted_in("kernel sums and particle-steps")
      .check("convergence", o.output);
  return costs;
}

using Levels = std::vector<std::pair<std::string, std::vector<double>>>;  // region → error per level
// One study's levels, a CSV row per region and level with the ratio to the previous level and
// the observed order log2(ratio); level_done is called after each.
Levels run_levels(const Study& st, ex::Output& out, const std::function<void()>& level_done) {
  Levels rows;
  std::size_t n = st.n0;
  for (long level = 0; level < st.levels; ++level, n = 2 * n - 1) {
    const Errors E = st.errors(n);
    level_done();
    rows.resize(E.size());
    for (std::size_t r = 0; r < E.size(); ++r) {
      auto& [region, errs] = rows[r];
      region = E[r].first;
      const double err = E[r].second, prev = errs.empty() ? NAN : errs.back();
      const double ratio = prev / err, order = std::log2(ratio);
      errs.push_back(err);
      out.row({double(n), st.h_ratio, err, ratio, order}, st.figure + "," + st.method + "," + region);
    }
  }
  return rows;
}

// A study's lines of the table, one per region: the errors at the coarsest and finest N and the
// observed order of each step. A scene that grew without bound has error inf from that N on: its
// line gives the orders up to there and the N at which it grew.
void print_orders(std::FILE* rep, const Study& st, const Levels& rows, const Setup& setup) {
  for (const auto& [region, errs] : rows) {
    std::fprintf(rep, "%-5s %-16s %-12s %6zu %11.4e %6zu %11.4e ", st.figure.c_str(), st.method.c_str(),
                 region.c_str(), st.n0, errs.front(), level_n(st.n0, st.levels - 1), errs.back());
    std::size_t g = 0, n_grew = st.n0;  // the first level that grew, and its N
    while (g < errs.size() && !std::isinf(errs[g])) {
      ++g;
      n_grew = 2 * n_grew - 1;
    }
    for (std::size_t k = 1; k < g; ++k) std::fprintf(rep, " %5.2f", std::log2(errs[k - 1] / errs[k]));
    if (g < errs.size()) {
      // Eq. 10 off the lattice: its operator's spectrum leaves the imaginary axis (docs/findings.md).
      const bool lost_sbp = st.figure.compare(0, 4, "fig4") == 0 && !methods::own_ends(st.method) && !setup.layout.uniform();
      std::fprintf(rep, "%s grew from N = %zu%s", g > 1 ? " " : "", n_grew,
                   lost_sbp ? " (loss of summation by parts; see --method sbp: the fig4 sbp rows)" : "");
    }
    std::fprintf(rep, "\n");
  }
}

// The table: its legend and header, then per study a line per region (print_orders). It is
// printed only once every study has run: a study that fails (an h too small for one estimate)
// must not leave half a table on standard output behind its error.
void print_table(std::FILE* rep, const Options& o, const std::vector<Study>& studies, const std::vector<Levels>& errors) {
  const Setup& setup = o.setup;
  const auto count = [&](const char* f) { return std::count(o.figures.begin(), o.figures.end(), f); };
  std::fprintf(rep, "kernel %s, %s layout, h = %g dx for Figs. 2-3 (sbp2: %g dx everywhere)%s\n", setup.kernel.name,
               setup.layout.describe().c_str(), o.h_ratio, methods::sbp2_h_ratio(setup.kernel),
               o.scene_levels == 0 ? " (scenes of Figs. 4-5 skipped)"
               : count("fig4") + count("fig4s") > 0 ? "; fig4 the square pulse, fig4s the smooth one"
                                                    : "");
  if (setup.seeds > 1 && setup.layout.jitter > 0)
    std::fprintf(rep, "Figs. 2-3 and 5: the largest error over seeds %u to %lu at each N\n", setup.layout.seed,
                 (unsigned long)(setup.layout.seed + setup.seeds - 1));
  std::fprintf(rep, "(an error nan: no particle of that N lies a support away from both ends)\n");
  std::fprintf(rep, "%-5s %-16s %-12s %6s %11s %6s %11s  observed orders log2(e_coarse / e_fine)\n", "fig",
               "method", "region", "N", "error", "N", "error");
  for (std::size_t k = 0; k < studies.size(); ++k) print_orders(rep, studies[k], errors[k], setup);
}

// Runs every study, one CSV row per (study, region, N); returns the errors of each.
std::vector<Levels> run_studies(const std::vector<Study>& studies, const std::vector<double>& costs, bool progress,
                                ex::Output& out) {
  out.line("figure,method,region,n,h_ratio,error,ratio,order");
  ex::Progress shown(std::accumulate(costs.begin(), costs.end(), 0.0), progress);  // check_work's total
  double done = 0;
  std::size_t next_cost = 0;
  std::vector<Levels> errors;
  for (const Study& st : studies) errors.push_back(run_levels(st, out, [&] { shown.tick(done += costs[next_cost++]); }));
  return errors;
}
}  // namespace

int main(int argc, char** argv) {
  return ex::run("convergence", [&] {
    // 1. Parameters.
    const Options o = parse(argc, argv);
    // 2. Outputs: opened now, so that a path that cannot be written fails before the work.
    ex::Output out(o.output);
    // 3. Every study, and the work, estimated before any level runs. W: the widest row's
    //    neighbours of Figs. 2–3 (scale-free at a fixed h/Δx).
    const double W = double(ex::band_width(o.setup.layout, std::size_t(o.n0) << std::min(o.levels - 1, 6L), o.h_ratio,
                                           o.setup.kernel));
    const std::vector<Study> studies = plan_studies(o, W);
    const std::vector<double> costs = check_work(o, studies, W);
    // 4. Run them.
    const std::vector<Levels> errors = run_studies(studies, costs, o.progress, out);
    // 5. Write the CSV.
    const std::string path = out.commit();
    // 6. Summary: the table.
    print_table(out.report(), o, studies, errors);
    if (path != "-") std::fprintf(out.report(), "wrote %s\n", path.c_str());
  });
}
