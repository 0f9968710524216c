// plate_stability — the 2D stability map: how fast the plate's semi-discrete heat equation can
// grow, max Re λ of κ∇² on the unknowns (examples/scenes/plate.hpp, plate::max_growth_rate: every
// eigenvalue, by the dense solver), against the disorder of the layout (--jitter, --seeds) and
// h/Δx (--h-ratios), for the corrected Laplacian (MSPH in 2D, exact for quadratics), its
// least-norm form (the same exactness, the smallest coefficients) and the pair form (Brookshaw's,
// symmetric). The 1D counterpart is `stability --map` (the bar's).
//
// Units: max Re λ divided by the exact plate's slowest decay rate 2π²κ/L² (case (a)): −1 on a
// fine lattice, a little above −1 on a coarse one; a positive value is a mode that grows at any
// Δt (forward Euler or Heun: no step removes it). Jitter 0 is the lattice, computed once.
// A layout on which the corrected Laplacian's moment system is singular at some particle (too
// few neighbours: small h on a disordered layout) is a refusal of that layout, written as
// `singular` in the CSV and n/a in the table, not an error of the program.
//
// What to look at: the pair form's rows, never above −1 by much, on every layout (a symmetric
// graph Laplacian: real, non-positive spectrum); the corrected form's, −1 on the lattice and
// near it while h/Δx ≥ 1.2, positive (growth) at h = Δx once the jitter reaches about 0.4; and
// how far the pair form's rate is from −1 off the lattice (it is not consistent there: the plate
// cools at the wrong rate); the least-norm form's, near −1 where the corrected one grows at
// J = 0.45, though not on every layout (h = 0.9 Δx, J = 0.49). docs/findings.md, finding 10.
//
// Build and run:   make && ./examples/plate_stability
// Sample runs:     ./examples/plate_stability --n 13 --h-ratios 1,1.5 --jitter 0,0.45 --seeds 1 -o -
//                  ./examples/plate_stability --n 25 --h-ratios 1 --jitter 0.4,0.45 --seeds 1,2,3,4,5
// Writes CSV:      method,h_ratio,jitter,seed,n,N,max_growth_rate,status  (max_growth_rate in units of
//                  2 pi^2 kappa / L^2; seed empty at jitter 0; status ok or singular, rate nan then)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "examples/scenes/plate.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/estimate.hpp"
#include "examples/support/output.hpp"
#include "sph.hpp"

namespace {

struct Options {
  long n = 17;
  std::vector<double> h_ratios = {1, 1.2, 1.5, 2}, jitters = {0, 0.1, 0.2, 0.3, 0.4, 0.45}, seeds = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  std::string output = "out/plate_stability.csv";
};

struct Cell {
  std::string method;
  double h_ratio, jitter;
  long seed;  // −1 at jitter 0
  std::size_t N;
  double rate;  // max Re λ / (2π²κ/L²); NaN when singular
};

// The Laplacians mapped, in the table's order (plane::laplacian but SPH's Eq. 11, inconsistent
// even on the lattice).
const char* const laplacians[] = {"corrected", "least_norm", "pair"};

ex::Cli command_line(Options& o) {
  ex::Cli cli("plate_stability",
              "The 2D stability map: max Re(lambda) of the plate's corrected, least-norm and pair Laplacians (every\n"
              "eigenvalue, dense) against the layout's jitter and h/dx, in units of the exact slowest decay rate\n"
              "2 pi^2 kappa / L^2.\n"
              "Usage: plate_stability [options]");
  cli.integer("--n", o.n, 5, 63, "particles a side (N = n^2 at most 3969: the dense solver)");
  cli.reals("--h-ratios", o.h_ratios, 0.5, 5, "smoothing lengths h / dx");
  cli.reals("--jitter", o.jitters, 0, 0.5, "jitters J, each site moved by up to +-J dx; 0: the lattice, once", false, true);
  cli.reals("--seeds", o.seeds, 1, 2147483647, "seeds of each jitter > 0 (whole numbers)");
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  return cli;
}

// Refusals the Cli's ranges do not say, then the work: a dense eigenproblem of about N² unknowns'
// entries per layout, 10 N³ flops (about 1 ns each), for each method.
void check(const Options& o) {
  for (double s : o.seeds)
    if (s != std::floor(s)) throw std::runtime_error("--seeds expects whole numbers, got '" + ex::fmt(s, 6) + "'");
  const double N = double(o.n * o.n), J = double(o.jitters.size()), S = double(o.seeds.size());
  const double layouts = double(o.h_ratios.size()) * (std::count(o.jitters.begin(), o.jitters.end(), 0.0) + (J - std::count(o.jitters.begin(), o.jitters.end(), 0.0)) * S);
  const double M = double(std::size(laplacians));
  ex::Work(M * layouts * N * N * N, M * layouts, 8, 16 * N * N).counted_in("flops").ns_each(1).no_progress_flag().check("plate_stability", o.output);
}

Cell one(const Options& o, const std::string& method, double h, double jitter, long seed) {
  plate::Config cfg;
  cfg.n = std::size_t(o.n);
  cfg.h_ratio = h;
  cfg.method = method;
  if (jitter > 0) {
    cfg.layout.kind = plane::Kind::jittered;
    cfg.layout.jitter = jitter;
    cfg.layout.seed = unsigned(seed);
  }
  const double pi = 3.14159265358979323846, slowest = 2 * pi * pi * cfg.kappa / (cfg.L * cfg.L);
  Cell c{method, h, jitter, jitter > 0 ? seed : -1, cfg.n * cfg.n, NAN};
  try {
    const plate::System S(cfg);
    c.rate = plate::max_growth_rate(S) / slowest;
  } catch (const std::invalid_argument& e) {  // a singular moment system: this layout is refused
    if (std::string(e.what()).find("singular") == std::string::npos) throw;
  }
  return c;
}

// The table: a row per method and h/dx, a column per jitter, the largest rate over the seeds
// ('+' marks growth; n/a: a seed refused and no other grew).
void summary(std::FILE* r, const Options& o, const std::vector<Cell>& cells) {
  std::fprintf(r, "The plate's stability map: max Re(lambda) / (2 pi^2 kappa / L^2), n = %ld, case (a), cubic kernel; the largest over seeds", o.n);
  for (double s : o.seeds) std::fprintf(r, "%s%.0f", s == o.seeds.front() ? " " : ",", s);
  std::fprintf(r, "\n(-1: the exact slowest decay; > 0, marked +: a mode that grows at any dt; n/a: a layout refused, its moment system singular)\n");
  std::fprintf(r, "%-10s %6s", "method", "h/dx");
  for (double j : o.jitters) std::fprintf(r, " %10s", (j == 0 ? std::string("lattice") : "J = " + ex::fmt(j, 3)).c_str());
  std::fprintf(r, "\n");
  for (const char* m : laplacians)
    for (double h : o.h_ratios) {
      std::fprintf(r, "%-10s %6g", m, h);
      for (double j : o.jitters) {
        double worst = -INFINITY;
        bool refused = false;
        for (const Cell& c : cells)
          if (c.method == m && c.h_ratio == h && c.jitter == j) {
            if (std::isnan(c.rate)) refused = true;
            else worst = std::max(worst, c.rate);
          }
        char cell[32];
        if (worst > 0) std::snprintf(cell, sizeof cell, "+%.2g", worst);
        else if (refused || worst == -INFINITY) std::snprintf(cell, sizeof cell, "n/a");
        else std::snprintf(cell, sizeof cell, "%.3f", worst);
        std::fprintf(r, " %10s", cell);
      }
      std::fprintf(r, "\n");
    }
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("plate_stability", [&] {
    // 1. Parameters; the output opened and the work checked before any of it.
    Options o;
    ex::Cli cli = command_line(o);
    cli.parse(argc, argv);
    ex::Output out(o.output);
    check(o);

    // 2. Every method, h/dx, jitter and seed (the lattice once): every eigenvalue of each.
    std::vector<Cell> cells;
    for (const char* m : laplacians)
      for (double h : o.h_ratios)
        for (double j : o.jitters) {
          if (j == 0) cells.push_back(one(o, m, h, 0, 0));
          else
            for (double s : o.seeds) cells.push_back(one(o, m, h, j, long(s)));
        }

    // 3. The CSV and the table.
    out.line("method,h_ratio,jitter,seed,n,N,max_growth_rate,status");
    for (const Cell& c : cells)
      out.line(c.method + "," + ex::fmt(c.h_ratio) + "," + ex::fmt(c.jitter) + "," + (c.seed < 0 ? "" : std::to_string(c.seed)) + "," +
               std::to_string(o.n) + "," + std::to_string(c.N) + "," + ex::fmt(c.rate) + "," + (std::isnan(c.rate) ? "singular" : "ok"));
    const std::string path = out.commit();
    summary(out.report(), o, cells);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
