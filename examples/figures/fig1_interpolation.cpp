// fig1_interpolation — Fig. 1 of the paper: y = x² sampled at X = {1, 2, …, 10} and fitted
// with SPH (Eq. 3) and CSPM (Eq. 5), evaluated on a fine grid over [1, 10], for several
// smoothing lengths h (absolute: the spacing is 1, so h = h/Δx here).
//
//   Eq. 3:  u^h(x) = Σ_J u_J w(x − x_J) Δx_J
//   Eq. 5:  u^h(x) = Σ_J u_J w(x − x_J) Δx_J / Σ_J w(x − x_J) Δx_J
//
// What to look at: with a large h the kernel is cut in half at x = 1 and x = 10 (Σ_J w Δx_J
// is about 1/2 there), so SPH loses about half the value; CSPM divides by that sum and
// repairs most of it (Eq. 5 reproduces a constant exactly, on any layout). With a small h
// (h < Δx) both oscillate between the points and are right only near the data.
// --kernel swaps the kernel of both sums: the quintic reaches 3h instead of 2h, so at the
// same h it averages over more points (SPH's loss spreads further in from the ends).
//
// Build and run:   make && ./examples/fig1_interpolation
// Sample runs:     ./examples/fig1_interpolation --h 0.6,1,2 --samples 181 -o out/fig1.csv
//                  ./examples/fig1_interpolation --kernel wendland_c2 -o - | head
// Writes CSV:      h,x,exact,sph,cspm   (one row per h and grid point)
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "sph.hpp"
#include "examples/support/estimate.hpp"

int main(int argc, char** argv) {
  return ex::run("fig1_interpolation", [&] {
    // 1. Parameters (the defaults reproduce Fig. 1).
    std::vector<double> hs = {0.5, 1, 1.5, 2.5};  // smoothing lengths h [same unit as x]
    long samples = 181;                           // evaluation points on [1, 10]
    ex::EstimateFlags est;                        // --kernel (Eq. 4's cubic spline by default)
    std::string output = "out/fig1_interpolation.csv";
    ex::Cli cli("fig1_interpolation",
                "Fig. 1: y = x^2 at X = 1..10 fitted with SPH (Eq. 3) and CSPM (Eq. 5).\n"
                "Usage: fig1_interpolation [options]");
    cli.reals("--h", hs, 0, 1e6, "smoothing lengths h (absolute, spacing is 1)", true);
    cli.integer("--samples", samples, 2, 10000000, "evaluation points on [1, 10]");
    est.add(cli, false);  // the ten points are the paper's: no layout flags
    bool progress = false;
    cli.flag("--progress", progress, "show progress on standard error (shown anyway on a terminal for long runs)");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);
    const sph::Kernel& K = est.K();

    // 2. The output, opened now so that a path that cannot be written fails before the work,
    //    and the work, estimated first: two sums over at most the ten points per row, and the
    //    writing, which is most of it; in memory, the ten points and a row at a time.
    ex::Output out(output);
    const double rows = double(hs.size()) * double(samples);
    ex::Work(rows * 2 * 10, rows, 5, 1e6).counted_in("kernel terms").check("fig1_interpolation", output);

    // 3. The data: y = x² at the ten points of the paper.
    sph::Vec X, y;
    for (int i = 1; i <= 10; ++i) {
      X.push_back(i);
      y.push_back(double(i) * i);
    }
    const auto exact = [](double x) { return x * x; };

    // 4. Fit on the grid and write one row per (h, x); record the largest errors.
    out.line("h,x,exact,sph,cspm");
    struct Err { double end = 0, interior = 0; };
    std::vector<Err> e_sph(hs.size()), e_cspm(hs.size());
    ex::Progress shown(rows, progress);
    for (std::size_t k = 0; k < hs.size(); ++k) {
      const sph::Particles P(X, hs[k], K);
      for (long i = 0; i < samples; ++i) {
        const double x = 1 + 9.0 * double(i) / double(samples - 1);
        const double u = exact(x), s = sph::sph_value(P, y, x), c = sph::cspm_value(P, y, x);
        out.row({hs[k], x, u, s, c});
        const bool end = (i == 0 || i == samples - 1);
        double& es = end ? e_sph[k].end : e_sph[k].interior;
        double& ec = end ? e_cspm[k].end : e_cspm[k].interior;
        es = std::max(es, std::abs(s - u));
        ec = std::max(ec, std::abs(c - u));
        shown.tick(double(k) * double(samples) + double(i + 1));
      }
    }
    const std::string path = out.commit();

    // 5. Summary: how far each fit is from y = x² at the two ends and inside.
    std::fprintf(out.report(), "Fig. 1: y = x^2, kernel %s; largest |error| (ends: x = 1 and x = 10)\n", K.name);
    std::fprintf(out.report(), "%8s %14s %14s %14s %14s\n", "h", "SPH ends", "SPH interior", "CSPM ends", "CSPM interior");
    for (std::size_t k = 0; k < hs.size(); ++k)
      std::fprintf(out.report(), "%8g %14.6g %14.6g %14.6g %14.6g\n", hs[k], e_sph[k].end, e_sph[k].interior, e_cspm[k].end,
                  e_cspm[k].interior);
    std::fprintf(out.report(), "SPH (Eq. 3) loses part of y at an end (about half once the support covers the neighbours): "
                 "the kernel is cut there, sum w dx = 1/2; CSPM (Eq. 5) divides by that sum; a larger h smooths more, "
                 "so both errors grow with h (docs/findings.md, finding 2)\n");
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  }, "--h");
}
