// plate_derivatives — Figs. 2 and 3 of the paper on the square: derivatives at the particles of
// the plate, with the largest error reported separately at the corners, along the edges, near
// them (within the kernel's support) and inside (examples/operators/plane.hpp).
//   --figure 2: the gradient of u = 100 sin x sin y on [0, pi]²: SPH (Eq. 6) against CSPM (Eq. 10
//               in 2D, the 2×2 moment matrix), exact ∇u = 100 (cos x sin y, sin x cos y).
//   --figure 3: the Laplacian of u = (x − ½)⁴ + (y − ½)⁴ on [0, 1]²: SPH (Eq. 11) against the
//               corrected Laplacian (MSPH in 2D: gradient and Hessian solved together), its
//               least-norm form (GMLS: the same exactness, the smallest coefficients) and the
//               symmetric pair form SPH codes use for conduction (Brookshaw), exact 12(x − ½)² + 12(y − ½)².
//
// What to look at: at a corner the kernel is cut to a quarter, and SPH keeps about a quarter of
// the slope there (half along an edge); CSPM's gradient is exact for linears at every particle,
// the corner included, and its error is the next Taylor term, first order where the neighbours
// lie on one side. For Fig. 3, SPH's Eq. 11 is wrong by O(1/Δx²) at the edges, the pair form by
// O(1) (it assumes a whole support), and both lose their consistency off the lattice; the
// corrected and least-norm Laplacians are exact for quadratics everywhere (--function quadratic:
// round-off at every particle), second order inside the lattice and first order near the edges
// and off the lattice.
// --levels K repeats the run at n, 2n − 1, 4n − 3, … (K sizes) and prints the observed orders per
// kind of particle; the CSV is that of the finest, or with --csv errors the table itself (the
// largest error per method, size and kind of particle: what scripts/gnuplot/plate_errors.gp draws).
//
// Build and run:   make && ./examples/plate_derivatives
// Sample runs:     ./examples/plate_derivatives --figure 3 --levels 4
//                  ./examples/plate_derivatives --figure 3 --layout jittered --seed 3 --levels 4
//                  ./examples/plate_derivatives --figure 2 --function linear --layout scattered -o -
// Writes CSV:      where,x,y,exact_x,exact_y,sph_x,sph_y,cspm_x,cspm_y  (--figure 2, one row per particle)
//                  where,x,y,exact,sph,corrected,least_norm,pair        (--figure 3)
//                  method,n,N,where,error          (--csv errors: one row per method, size, kind)
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "examples/operators/plane.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/estimate.hpp"
#include "examples/support/output.hpp"
#include "examples/support/plane_cli.hpp"
#include "sph.hpp"

namespace {

const double pi = 3.14159265358979323846;

// The fields of --function, with their gradient and Laplacian; the domain is the figure's.
struct Field {
  const char* text;
  double (*u)(double, double);
  double (*u_x)(double, double);
  double (*u_y)(double, double);
  double (*lap)(double, double);
};
Field field(int figure, const std::string& name) {
  if (name == "linear")
    return {"2 + 3x - 5y", [](double x, double y) { return 2 + 3 * x - 5 * y; }, [](double, double) { return 3.0; },
            [](double, double) { return -5.0; }, [](double, double) { return 0.0; }};
  if (name == "quadratic")
    return {"1 - 2x + 3y + 4x^2 - 5xy + 6y^2",
            [](double x, double y) { return 1 - 2 * x + 3 * y + 4 * x * x - 5 * x * y + 6 * y * y; },
            [](double x, double y) { return -2 + 8 * x - 5 * y; }, [](double x, double y) { return 3 - 5 * x + 12 * y; },
            [](double, double) { return 20.0; }};
  if (figure == 2)
    return {"100 sin x sin y", [](double x, double y) { return 100 * std::sin(x) * std::sin(y); },
            [](double x, double y) { return 100 * std::cos(x) * std::sin(y); },
            [](double x, double y) { return 100 * std::sin(x) * std::cos(y); },
            [](double x, double y) { return -200 * std::sin(x) * std::sin(y); }};
  return {"(x - 1/2)^4 + (y - 1/2)^4", [](double x, double y) { return std::pow(x - 0.5, 4) + std::pow(y - 0.5, 4); },
          [](double x, double) { return 4 * std::pow(x - 0.5, 3); }, [](double, double y) { return 4 * std::pow(y - 0.5, 3); },
          [](double x, double y) { return 12 * (x - 0.5) * (x - 0.5) + 12 * (y - 0.5) * (y - 0.5); }};
}

struct Options {
  long figure = 2, n = 21, levels = 1;
  double h_ratio = 1.5;
  std::string function = "paper", csv = "particles", output = "out/plate_derivatives.csv";
  ex::PlaneFlags flags;
};

// One size: the largest |error| of each method at each kind of particle.
struct Level {
  std::size_t n, N;
  std::vector<std::vector<double>> error;  // [method][Where]
};
std::vector<std::string> method_names(int figure) {
  return figure == 2 ? std::vector<std::string>{"SPH (Eq. 6)", "CSPM (Eq. 10)"}
                     : std::vector<std::string>{"SPH (Eq. 11)", "corrected (MSPH)", "least-norm (GMLS)", "pair (Brookshaw)"};
}

// The estimates at n particles a side, their errors, and (for the finest size) the CSV rows.
Level evaluate(const Options& o, std::size_t n, ex::Output* out) {
  const Field f = field(int(o.figure), o.function);
  const double side = o.figure == 2 ? pi : 1;
  const plane::Plate P = plane::make_plate(side, n, o.flags.plane_layout());
  const plane::Cloud C(P, o.h_ratio * P.dx, o.flags.K());
  std::vector<sph::Vec> cols;  // exact, then each method (Fig. 2: x and y components)
  sph::Vec u(P.size()), ex_x(P.size()), ex_y(P.size()), ex_l(P.size());
  for (std::size_t I = 0; I < P.size(); ++I) {
    u[I] = f.u(P.x[I], P.y[I]);
    ex_x[I] = f.u_x(P.x[I], P.y[I]);
    ex_y[I] = f.u_y(P.x[I], P.y[I]);
    ex_l[I] = f.lap(P.x[I], P.y[I]);
  }
  if (o.figure == 2) {
    const plane::Gradient S = plane::sph_grad(C), G = plane::cspm_grad(C);
    cols = {ex_x, ex_y, S.x.apply(u), S.y.apply(u), G.x.apply(u), G.y.apply(u)};
  } else {
    cols = {ex_l, plane::sph_lap(C).apply(u), plane::corrected_lap(C).apply(u), plane::least_norm_lap(C).apply(u),
            plane::pair_lap(C).apply(u)};
  }
  const std::size_t per = o.figure == 2 ? 2 : 1, methods = cols.size() / per - 1;
  Level lv{n, P.size(), std::vector<std::vector<double>>(methods, std::vector<double>(4, 0))};
  for (std::size_t I = 0; I < P.size(); ++I) {
    const ex::Where w = ex::where(P, I, C.support());
    std::vector<double> row = {P.x[I], P.y[I]};
    for (const sph::Vec& c : cols) row.push_back(c[I]);
    for (std::size_t m = 0; m < methods; ++m)
      for (std::size_t k = 0; k < per; ++k) {
        double& e = lv.error[m][std::size_t(w)];
        e = std::max(e, std::abs(cols[(m + 1) * per + k][I] - cols[k][I]));
      }
    if (out) out->row(row, ex::where_name(w));
  }
  return lv;
}

ex::Cli command_line(Options& o) {
  ex::Cli cli("plate_derivatives",
              "Figs. 2 and 3 on the square: the gradient of 100 sin x sin y on [0, pi]^2 (SPH Eq. 6, CSPM Eq. 10) or the\n"
              "Laplacian of (x - 1/2)^4 + (y - 1/2)^4 on [0, 1]^2 (SPH Eq. 11, the corrected and the pair forms), with the\n"
              "largest error at the corners, along the edges, near them and inside.\n"
              "Usage: plate_derivatives [options]");
  cli.integer("--figure", o.figure, 2, 3, "2: the gradient; 3: the Laplacian");
  cli.integer("--n", o.n, 3, 2001, "particles a side (both ends included), dx = side / (n - 1); scattered: about n^2 in all");
  cli.real("--h-ratio", o.h_ratio, 0.5, 5, "smoothing length h / dx", false);
  cli.choice("--function", o.function, {"paper", "linear", "quadratic"},
             "the field: the figure's (paper), 2 + 3x - 5y (CSPM's gradient must be exact) or a quadratic (the corrected Laplacian must be)");
  cli.integer("--levels", o.levels, 1, 6, "sizes n, 2n - 1, 4n - 3, ...: the observed orders per kind of particle");
  cli.choice("--csv", o.csv, {"particles", "errors"},
             "what the CSV holds: every particle of the finest size, or the largest error per method, size and kind of particle");
  o.flags.add(cli);
  cli.text("--output", o.output, "FILE", "CSV file to write (of the finest size), - for standard output", "-o");
  return cli;
}

// The work before any of it: every size's kernel sums (the estimates build about 40 terms a
// neighbour) and the finest size's operators, 8 B a coefficient and 4 a column, four at once.
void estimate(const Options& o) {
  const double W = ex::plane_row_width(o.h_ratio, o.flags.K());
  double sums = 0, N = 0;
  for (long k = 0; k < o.levels; ++k) {
    const double n = double(o.n - 1) * std::pow(2.0, double(k)) + 1;
    N = n * n;
    sums += 40 * N * W;
  }
  const double memory = 4 * ex::sparse_bytes(N, W) + 200 * N;
  // (and the kernel's first touch of that memory, about 1.5 s a GB on this machine: 6.7 s of
  // system time at 4.3 GB, measured, with a quintic at h = 4 dx)
  ex::Work(sums, N, o.figure == 2 ? 9 : 7, memory)
      .counted_in("kernel terms").ns_each(2).plus(1.5e-9 * memory, "the pages of its memory").no_progress_flag()
      .check("plate_derivatives", o.output);
}

// --csv errors: the summary's table as rows (a method's short name, as the plots spell it).
void error_rows(ex::Output& out, const Options& o, const std::vector<Level>& levels) {
  const std::vector<std::string> names = o.figure == 2 ? std::vector<std::string>{"sph", "cspm"}
                                                       : std::vector<std::string>{"sph", "corrected", "least_norm", "pair"};
  for (std::size_t m = 0; m < names.size(); ++m)
    for (const Level& lv : levels)
      for (std::size_t w = 0; w < 4; ++w)
        out.line(names[m] + "," + std::to_string(lv.n) + "," + std::to_string(lv.N) + "," + ex::where_name(ex::Where(w)) +
                 "," + ex::fmt(lv.error[m][w]));
}

void summary(std::FILE* r, const Options& o, const std::vector<Level>& levels) {
  const std::vector<std::string> names = method_names(int(o.figure));
  const Field f = field(int(o.figure), o.function);
  std::fprintf(r, "Fig. %ld on the square: %s of u = %s; %s layout, h = %g dx, %s kernel; largest |error|%s\n", o.figure,
               o.figure == 2 ? "the gradient (max of both components)" : "the Laplacian", f.text,
               o.flags.plane_layout().describe().c_str(), o.h_ratio, o.flags.kernel.c_str(),
               levels.size() > 1 ? " and the observed order against the size before" : "");
  std::fprintf(r, "(corner: the 4 corners; edge: on an edge; near: within the support of an edge; inside: the rest)\n");
  std::fprintf(r, "%-18s %6s %8s %16s %16s %16s %16s\n", "method", "n", "N", "corner", "edge", "near", "inside");
  for (std::size_t m = 0; m < names.size(); ++m)
    for (std::size_t k = 0; k < levels.size(); ++k) {
      std::fprintf(r, "%-18s %6zu %8zu", k == 0 ? names[m].c_str() : "", levels[k].n, levels[k].N);
      for (std::size_t w = 0; w < 4; ++w) {
        const double e = levels[k].error[m][w];
        char order[16] = "";
        if (k > 0 && e > 0) std::snprintf(order, sizeof order, " (%.2f)", std::log2(levels[k - 1].error[m][w] / e));
        std::fprintf(r, " %9.3e%7s", e, order);
      }
      std::fprintf(r, "\n");
    }
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("plate_derivatives", [&] {
    // 1. Parameters (the defaults: Fig. 2's 21 particles a side, h = 1.5 dx, on the lattice).
    Options o;
    ex::Cli cli = command_line(o);
    cli.parse(argc, argv);
    ex::Output out(o.output);  // opened now: a path that cannot be written fails before the work
    estimate(o);

    // 2. Each size in turn; the finest writes its rows (or, --csv errors, every size its errors).
    const bool particles = o.csv == "particles";
    out.line(!particles ? "method,n,N,where,error"
             : o.figure == 2 ? "where,x,y,exact_x,exact_y,sph_x,sph_y,cspm_x,cspm_y" : "where,x,y,exact,sph,corrected,least_norm,pair");
    std::vector<Level> levels;
    for (long k = 0; k < o.levels; ++k) {
      const std::size_t n = std::size_t(o.n - 1) * (std::size_t(1) << k) + 1;
      levels.push_back(evaluate(o, n, particles && k + 1 == o.levels ? &out : nullptr));
    }
    if (!particles) error_rows(out, o, levels);

    // 3. The CSV, and how far each method is from the exact derivative.
    const std::string path = out.commit();
    summary(out.report(), o, levels);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
