// plate_heat — Fig. 5 of the paper on the square: heat conduction in the plate [0, L]², L = 0.1 m,
// κ = k/(ρc) = 1, initially at T = 0. (a) --case all-hot: T = 1 on all four edges; (b) --case
// insulated: T = 1 on three edges, ∂T/∂x = 0 on x = L. The Laplacian is the corrected one (MSPH in
// 2D, exact for quadratics) on the particles and their mirrors, forward Euler as in the paper, and
// the field at several times against the exact product of two rod solutions (examples/scenes/plate.hpp).
//
// What to look at: the heat enters from the edges and fastest at the corners, where two edges
// meet; the plate tends to T = 1 on the time scale L²/(2π²κ) ≈ 0.5 ms ((b): the slowest mode,
// (1/4 + 1)π²κ/L², lives about 1.6 times longer). The largest error is at the first output
// time, along the edges where the front is steepest. On the lattice the error falls at order 2
// (--levels 4: n = 21 to 161); off it (--layout jittered, scattered) the corrected Laplacian's
// truncation is first order, yet the field still converges at about order 2 (docs/findings.md,
// finding 10); --method pair is stable by construction but off the lattice converges to the wrong
// answer; --method sph (Eq. 11) is not even consistent on the lattice.
// Δt is --dt-factor times the largest stable step 2/ρ(κ∇²), ρ by power iteration on the assembled
// operator (Gershgorin's bound first, for the cost estimate); --dt-factor above 1 and --integrator
// leapfrog grow and stop with exit status 3. --growth-rate adds the largest real part of the
// operator's spectrum (the dense eigenvalue solver, at most 4000 particles); --measure-limit finds
// the step limit by bisection on the march, beside the predicted one.
//
// Build and run:   make && ./examples/plate_heat
// Sample runs:     ./examples/plate_heat --case both --levels 4 --times 0.002 -o out/plate_orders.csv
//                  ./examples/plate_heat --layout jittered --seed 3 --n 21 --growth-rate
//                  ./examples/plate_heat --n 21 --measure-limit --times 0.001
//                  ./examples/plate_heat --dt-factor 1.05     (stops: exit status 3)
// Writes CSV:      case,t,x,y,T,T_exact   (one row per case, output time and particle; --levels: the finest)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "examples/scenes/plate.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/estimate.hpp"
#include "examples/support/output.hpp"
#include "examples/support/plane_cli.hpp"
#include "sph.hpp"

namespace {

struct Options {
  plate::Config cfg;
  std::string which = "all-hot", integrator = "euler", output = "out/plate_heat.csv";
  long n = long(cfg.n), levels = 1;
  bool growth_rate = false, measure_limit = false, progress = false;
  ex::PlaneFlags flags;
  std::vector<plate::Case> cases;
};

ex::Cli command_line(Options& o) {
  plate::Config& cfg = o.cfg;
  ex::Cli cli("plate_heat",
              "Fig. 5 on the square: heat conduction in the plate [0, 0.1]^2 against the exact product of two rod solutions.\n"
              "Usage: plate_heat [options]");
  cli.choice("--case", o.which, {"all-hot", "insulated", "both"},
             "(a) T = 1 on all four edges, (b) T = 1 on three and dT/dx = 0 on x = L, or both");
  cli.integer("--n", o.n, 3, 2001, "particles a side, both ends included, dx = L / (n - 1) (scattered: about n^2 in all)");
  cli.real("--h-ratio", cfg.h_ratio, 0.5, 3, "smoothing length h / dx", true);
  cli.choice("--method", cfg.method, plane::laplacian_names(),
             "the Laplacian: corrected = MSPH in 2D (exact for quadratics), pair = Brookshaw's symmetric form, sph = Eq. 11");
  cli.choice("--integrator", o.integrator, {"euler", "heun", "leapfrog"},
             "forward Euler (the paper's), heun (second order in time, the same stable dt), leapfrog (Richardson's: grows)");
  cli.real("--dt-factor", cfg.dt_factor, 0, 100, "dt as a fraction of the largest stable step 2/rho(kappa Laplacian)", true);
  cli.reals("--times", cfg.times, 0, 10, "output times [s], in any order; duplicates are written once", true);
  cli.integer("--levels", o.levels, 1, 5, "sizes n, 2n - 1, 4n - 3, ...: the observed order of the largest error at each time");
  o.flags.add(cli);
  cli.flag("--growth-rate", o.growth_rate, "also the largest real part of the operator's spectrum (dense; at most 4000 particles)");
  cli.flag("--measure-limit", o.measure_limit, "also the step limit measured by bisection on the march (4000 steps a trial)");
  cli.flag("--progress", o.progress, "show progress on standard error");
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  return cli;
}

void configure(Options& o, const ex::Cli& cli) {
  plate::Config& cfg = o.cfg;
  cfg.n = std::size_t(o.n);
  cfg.kernel = o.flags.K();
  cfg.layout = o.flags.plane_layout();
  cfg.integrator = o.integrator == "heun" ? sph::Integrator::heun
                   : o.integrator == "leapfrog" ? sph::Integrator::leapfrog : sph::Integrator::euler;
  std::sort(cfg.times.begin(), cfg.times.end());
  cfg.times.erase(std::unique(cfg.times.begin(), cfg.times.end()), cfg.times.end());
  if (o.which != "insulated") o.cases.push_back(plate::Case::all_hot);
  if (o.which != "all-hot") o.cases.push_back(plate::Case::insulated);
  const double finest = double(o.n - 1) * std::pow(2.0, double(o.levels - 1)) + 1;
  if (finest > 2001) cli.error("--n " + std::to_string(o.n) + " with --levels " + std::to_string(o.levels) +
                               " reaches n = " + ex::fmt(finest, 6) + " particles a side; at most 2001");
  if (o.growth_rate && finest * finest > 4000)
    cli.error("--growth-rate: the dense eigenvalue solver takes at most 4000 particles, and n = " + ex::fmt(finest, 6) +
              " a side has " + ex::fmt(finest * finest, 6) + "; use --n 61 or less (and --levels 1)");
}

// One case at one size: its system, its limits and its run.
struct Run {
  std::unique_ptr<plate::System> S;
  double dt_stable = 0, dt_safe = 0, growth = NAN, measured = NAN;
  plate::Result R;
};

// The memory and the build before anything is built (the operator with its mirrors, 12 B a
// neighbour, twice while folding; the fields; the build about 5 us a particle of every size and
// case), then, once the systems are, the steps with Gershgorin's step, a lower bound of the
// stable one: an upper bound of the work.
void check_memory(const Options& o) {
  const double n = double(o.n - 1) * std::pow(2.0, double(o.levels - 1)) + 1, N = n * n * 1.2;  // with the mirrors
  const double W = ex::plane_row_width(o.cfg.h_ratio, o.cfg.kernel);
  double built = 0, spectra = 0;  // particles built, over the sizes, and --growth-rate's N³ (its dense QR)
  for (long k = 0; k < o.levels; ++k) {
    const double Nk = std::pow(double(o.n - 1) * std::pow(2.0, double(k)) + 1, 2);
    built += Nk;
    spectra += o.growth_rate ? Nk * Nk * Nk : 0;
  }
  const double finest = n * n, dense = o.growth_rate ? 3 * 8 * finest * finest : 0;  // (the matrix, its copies)
  const double cases = double(o.cases.size());
  ex::Work(0, 0, 0, 3 * ex::sparse_bytes(N, W) + 200 * N + dense)
      .plus(5e-6 * built * cases, "building the systems, before the march is estimated")
      .plus(2e-9 * spectra * cases, "the dense spectra of --growth-rate")  // (1.7 ns an N³ measured at N = 3969)
      .no_progress_flag().check("plate_heat", o.output);
}
double steps_of(const plate::Config& cfg, double dt) {
  if (!(dt > 0) || cfg.times.back() / dt > ex::max_steps)
    throw std::runtime_error("--times / --dt-factor: more than the " + ex::human_count(ex::max_steps) + " steps a run may take");
  double steps = 0, t = 0;
  for (double t_out : cfg.times) {
    steps += std::max(1.0, std::ceil((t_out - t) / dt * (1 - 1e-9)));
    t = t_out;
  }
  return steps;
}
double check_work(const Options& o, const std::vector<Run>& runs) {
  double cost = 0, rows = 0, total = 0;
  const double rates = o.cfg.integrator == sph::Integrator::heun ? 2 : 1;
  for (const Run& r : runs) {
    const double N = double(r.S->P.size()), W = double(r.S->K.col.size()) / N;
    const double steps = steps_of(r.S->cfg, r.S->cfg.dt_factor * r.dt_safe);
    total += steps;
    // 10 ns a particle-step at ~30 neighbours; ρ: 1000 products, each half as dear again as a step
    // (System::linear copies its input first); the build, about 5 us a particle, and the exact
    // product at every output time, 2.5 us a particle (measured at 10⁶ particles: docs/speed.md)
    cost += N * W * (rates * steps + 1500) / 10 + 500 * N + 250 * N * double(r.S->cfg.times.size());
    if (o.measure_limit) cost += N * W * 4000 * 12 / 10;
    rows = double(o.cfg.times.size()) * N;
  }
  ex::Work(cost, rows * double(o.cases.size()), 6, 0).noting("at most: steps counted with Gershgorin's lower bound of the stable dt")
      .check("plate_heat", o.output);
  return total;
}

// Each case at each size: build, the limits (and the spectrum, measured limit when asked), march.
std::vector<std::vector<Run>> run_all(Options& o) {
  check_memory(o);
  std::vector<std::vector<Run>> all(std::size_t(o.levels));
  for (long k = 0; k < o.levels; ++k)
    for (plate::Case c : o.cases) {
      plate::Config cfg = o.cfg;
      cfg.edges = c;
      cfg.n = std::size_t(o.n - 1) * (std::size_t(1) << k) + 1;
      Run r;
      r.S = std::make_unique<plate::System>(cfg);
      r.dt_safe = plate::dt_safe(*r.S);
      all[std::size_t(k)].push_back(std::move(r));
    }
  double total = 0;
  for (const auto& level : all) total += check_work(o, level);
  ex::Progress shown(total, o.progress);
  double done = 0;
  for (auto& level : all)
    for (Run& r : level) {
      r.dt_stable = plate::dt_stable(*r.S);
      if (o.growth_rate) r.growth = plate::max_growth_rate(*r.S);
      if (o.measure_limit) r.measured = plate::measured_limit(*r.S, r.dt_stable);
      r.R = plate::run(*r.S, r.dt_stable, true, [&](std::size_t s) { shown.tick(done + double(s)); });
      done += double(r.R.steps);
      if (r.R.blew_up) {
        std::fprintf(stderr, "plate_heat: case %s grew without bound at step %zu (t = %.4g s, dt = %.4g s): |T| above %g or "
                     "not finite.\nLikely cause: %s\n", plate::case_name(r.S->cfg.edges), r.R.blowup_step, r.R.blowup_time,
                     r.R.dt, o.cfg.blowup * o.cfg.T_hot, plate::blowup_cause(o.cfg).c_str());
        if (o.growth_rate) std::fprintf(stderr, "plate_heat: the operator's largest real part: max Re(lambda) = %.4e /s\n", r.growth);
        throw ex::Exit{3};
      }
    }
  shown.tick(total);
  return all;
}

void write_fields(ex::Output& out, const std::vector<Run>& finest) {
  out.line("case,t,x,y,T,T_exact");
  for (const Run& r : finest)
    for (const plate::Profile& p : r.R.profiles)
      for (std::size_t I = 0; I < p.T.size(); ++I)
        out.row({p.t, r.S->P.x[I], r.S->P.y[I], p.T[I], p.T_exact[I]}, plate::case_name(r.S->cfg.edges));
}

void summary_of(std::FILE* f, const Options& o, const std::vector<std::vector<Run>>& all, std::size_t c) {
  const Run& first = all[0][c];
  std::fprintf(f, "  %s:\n", plate::case_name(first.S->cfg.edges));
  std::fprintf(f, "    %6s %8s %11s %11s %8s", "n", "N", "dt [s]", "2/rho [s]", "steps");
  if (o.measure_limit) std::fprintf(f, " %12s %9s", "measured [s]", "predicted/measured");
  if (o.growth_rate) std::fprintf(f, " %14s", "max Re(lambda)");
  std::fprintf(f, "\n");
  for (const auto& level : all) {
    const Run& r = level[c];
    std::fprintf(f, "    %6zu %8zu %11.4e %11.4e %8zu", r.S->cfg.n, r.S->P.size(), r.R.dt, r.dt_stable, r.R.steps);
    if (o.measure_limit) std::fprintf(f, " %12.4e %9.4f", r.measured, r.dt_stable / r.measured);
    if (o.growth_rate) std::fprintf(f, " %14.4e", r.growth);
    std::fprintf(f, "\n");
  }
  std::fprintf(f, "    %12s %6s %16s %8s %8s\n", "t [s]", "n", "max |T - T_exact|", "where", "order");
  for (std::size_t t = 0; t < o.cfg.times.size(); ++t)
    for (std::size_t k = 0; k < all.size(); ++k) {
      const Run& r = all[k][c];
      const plate::Profile& p = r.R.profiles[t];
      const double support = r.S->cfg.kernel.support * r.S->cfg.h_ratio * r.S->P.dx;
      char order[16] = "";
      if (k > 0) std::snprintf(order, sizeof order, "%.2f", std::log2(all[k - 1][c].R.profiles[t].max_error / p.max_error));
      const std::string t_text = k == 0 ? ex::fmt(p.t, 6) : "";
      std::fprintf(f, "    %12s %6zu %16.4e %8s %8s\n", t_text.c_str(), r.S->cfg.n, p.max_error,
                   ex::where_name(ex::where(r.S->P, p.worst, support)), order);
    }
}

void summary(std::FILE* f, const Options& o, const std::vector<std::vector<Run>>& all) {
  const plate::Config& cfg = o.cfg;
  std::fprintf(f, "Fig. 5 on the plate: %s, h = %g dx, %s kernel, %s Laplacian, mirror edges, %s, dt = %g x the stable step\n",
               cfg.layout.describe().c_str(), cfg.h_ratio, cfg.kernel.name, cfg.method.c_str(), o.integrator.c_str(),
               cfg.dt_factor);
  for (std::size_t c = 0; c < o.cases.size(); ++c) summary_of(f, o, all, c);
  if (o.growth_rate)
    std::fprintf(f, "  max Re(lambda) > 0: a mode that grows at every dt (as e^{Re(lambda) t}); <= 0 (to round-off): none\n");
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("plate_heat", [&] {
    // 1. Parameters: the scene's (plate::Config) unless a flag says otherwise.
    Options o;
    ex::Cli cli = command_line(o);
    cli.parse(argc, argv);
    configure(o, cli);
    ex::Output out(o.output);  // opened now: a path that cannot be written fails before the work

    // 2. The systems, the work estimated, the limits, the march (status 3 if it grows).
    const std::vector<std::vector<Run>> all = run_all(o);

    // 3. The fields of the finest size; 4. the summary.
    write_fields(out, all.back());
    const std::string path = out.commit();
    summary(out.report(), o, all);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
