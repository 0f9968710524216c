// fig3_second_derivative — Fig. 3 of the paper: the second derivative of u = (x − 0.5)⁴ on
// [0, 1] from its values at N = 21 particles (both ends included), output at the particles:
// SPH (Eq. 11) against CSPM (Eq. 12), with MSPH (reference [3]) and the exact derivative.
//
//   Eq. 11: (∂²u/∂x²)_I ≈ Σ_J u_J (∂²w_IJ/∂x²) Δx_J
//   Eq. 12: (∂²u/∂x²)_I = [Σ_J (u_J − u_I) S_IJ Δx_J − (∂u/∂x)_I Σ_J (x_J − x_I) S_IJ Δx_J]
//                         / [½ Σ_J (x_J − x_I)² S_IJ Δx_J],   (∂u/∂x)_I from Eq. 10,
//           S_IJ = |∂w_IJ/∂x| (--weight absgrad, the paper's) or w_IJ (--weight kernel).
//   MSPH:   Eq. 8 to the quadratic term, weighted with ∂w/∂x and with w: two equations for
//           u_x and u_xx at each particle, solved together (exact for any quadratic u).
//
// What to look at: the paper's artifact. With S = |∂w/∂x| CSPM is exactly 0 (to round-off)
// at both end particles, where the exact value for the paper's u is 3: every neighbour lies
// on one side, so S = ∓∂w/∂x there and the first sum of Eq. 12 equals Eq. 10's (∂u/∂x)_I
// times the second; the numerator cancels whatever u is. CSPM is also poor at the particles
// next to the ends (within the kernel's support of one); in the middle its error is the x⁴
// term of Eq. 8's remainder. SPH is far off at the ends, next to them, and in the middle
// too. MSPH (column msph), which solves for u_x and u_xx together, is the remedy shown by
// default: first order at the ends (try --n 41, 81, 161), second order inside.
// The fields of --function (the interval stays [0, 1]):
//   paper      u = (x − 0.5)⁴       u_xx = 12 (x − 0.5)², 3 at both ends (Fig. 3)
//   100cos     u = 100 cos x        u_xx = −100 cos x
//   linear     u = 2 + 3x           u_xx = 0: CSPM's ends are then right (the cancelling
//                                   numerator is 0), and so is every other particle of CSPM
//                                   and MSPH, to round-off, on any layout
//   quadratic  u = 1 − 2x + 3x²     u_xx = 6: MSPH must give it to round-off at every particle,
//                                   ends included, on any layout; CSPM still 0 at the ends
//   exp        u = eˣ               u_xx = eˣ: no symmetry about x = 0.5 to hide behind
// The other switches, with the defaults otherwise:
//   --virtual K  the paper's virtual points, K per end at the end spacing (column
//                cspm_virtual); their u comes from the formula, which needs u known beyond
//                [0, 1]. They must cover the kernel's support beyond the end, K·Δx_end ≥ κh
//                (the outermost one has a half cell, so it must carry no weight): with K = 3
//                for the cubic spline at the default h = 1.5 Δx (κh = 3 Δx; K = 5 for the
//                quintic) the ends reach the accuracy of the middle.
//   --weight kernel  S = w: the numerator no longer cancels, but the end value is wrong, and
//                stays wrong as N grows (try --n 41, 81, 161): the one-sided error of Eq. 10's
//                u_x, O(h), is of the same order as u_xx's term in Eq. 12's numerator.
//   --graded     the paper's "finer spacing near the boundary" (sph::graded_layout, β = 0.5:
//                end spacing → 0.5 Δx as N grows, middle → 1.29 Δx), h still h-ratio × the
//                mean Δx. It does NOT remove the zero: the end particle is still one-sided,
//                so Eq. 12 with |∂w/∂x| is still exactly 0 there. With the same h the zone of
//                bad values (the support, in x) does not shrink; it holds more particles. Only
//                with h reduced along with the spacing (--graded --h-ratio 0.75) does the zone
//                halve, while SPH gets much worse (h is then below the middle spacing). Virtual
//                points continue the fine end spacing, so they need about twice as many
//                (K = 6 with --h-ratio 1.5, K = 3 with 0.75).
//   --jitter J --seed S  interior particles moved by up to ±J Δx; not with --graded.
//   --kernel     the kernel of every sum (quintic: support 3h; wendland_c2: 2h).
// docs/paper.md states the conventions (cells, kernel derivatives, h as a ratio).
//
// Build and run:   make && ./examples/fig3_second_derivative
// Sample runs:     ./examples/fig3_second_derivative --virtual 3 -o out/fig3_virtual.csv
//                  ./examples/fig3_second_derivative --weight kernel --graded -o - | head
//                  ./examples/fig3_second_derivative --function quadratic --jitter 0.3 --seed 7
// Writes CSV:      x,exact,sph,cspm,msph             (one row per particle)
//                  x,exact,sph,cspm,msph,cspm_virtual  (with --virtual K, K > 0)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "examples/support/band_width.hpp"
#include "examples/support/estimate.hpp"
#include "examples/figures/at_particles.hpp"
#include "sph.hpp"
#include "examples/operators/layout.hpp"

namespace {

// The fields of --function on [0, 1], each with its exact second derivative.
struct Field {
  const char* name;        // the --function value
  const char* u_text;      // u(x), as printed
  const char* u_xx_text;   // its second derivative, as printed
  double (*u)(double);
  double (*u_xx)(double);
};
const Field fields[] = {
    {"paper", "(x - 0.5)^4", "12 (x - 0.5)^2", [](double x) { return std::pow(x - 0.5, 4); },
     [](double x) { return 12 * (x - 0.5) * (x - 0.5); }},
    {"100cos", "100 cos x", "-100 cos x", [](double x) { return 100 * std::cos(x); },
     [](double x) { return -100 * std::cos(x); }},
    {"linear", "2 + 3x", "0", [](double x) { return 2 + 3 * x; }, [](double) { return 0.0; }},
    {"quadratic", "1 - 2x + 3x^2", "6", [](double x) { return 1 - 2 * x + 3 * x * x; }, [](double) { return 6.0; }},
    {"exp", "e^x", "e^x", [](double x) { return std::exp(x); }, [](double x) { return std::exp(x); }},
};


// The work, estimated before any operator is built: every operator has the band width W of the
// widest row (neighbours ≈ 2·support·h/Δx + 1), 8 B a coefficient; MSPH holds four of them at
// once (its two operators, returned as a pair), the most of any estimate. The kernel sums are
// about 16 N (W + 20) for the three estimates and their applications.
void estimate(const sph::Particles& P, std::size_t K, const std::string& output) {
  const double W = double(ex::band_width(P)), rows = double(P.size()), Nv = double(P.size() + 2 * K);
  const double sums = 16 * rows * (W + 20) + (K > 0 ? 6 * Nv * (W + 20) : 0);
  const double memory = 4 * ex::operator_bytes(rows, W) + 200 * rows;  // + positions, cells, u, the columns
  ex::Work(sums, rows, K > 0 ? 6 : 5, memory)
      .counted_in("kernel sums").ns_each(5).no_progress_flag()
      .check("fig3_second_derivative", output);
}

// MSPH needs two neighbours at every particle (h/Δx > 1 on a uniform layout); below that its
// column is nan, and the run says so instead of failing the other estimates.
sph::Vec msph_or_nan(const sph::Particles& P, const sph::Vec& u) {
  try {
    return sph::msph_dx_dxx(P).second.apply(u);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "fig3_second_derivative: note: column msph is nan: %s\n", e.what());
    return sph::Vec(P.size(), NAN);
  }
}

// The value CSPM gives at the two ends (the paper's zero with absgrad), and with virtual points.
// The artifact is a zero where the exact value is not: measured against the exact ends.
void ends(std::FILE* r, const sph::Vec& d_cspm, const sph::Vec& exact, std::size_t K, const sph::Vec& d_virtual) {
  const double c0 = d_cspm.front(), c1 = d_cspm.back(), e0 = exact.front(), e1 = exact.back();
  const double end_scale = std::max(std::abs(e0), std::abs(e1));
  const bool zero = end_scale > 0 && std::max(std::abs(c0), std::abs(c1)) <= 1e-9 * end_scale;
  std::fprintf(r, "CSPM at the ends: %.3g and %.3g (exact %.6g and %.6g)%s\n", c0, c1, e0, e1,
               zero ? ": 0 to round-off, Eq. 12 with |dw/dx| cancels on a one-sided end; "
                      "remedies: column msph, or --virtual K"
                    : "");
  if (K > 0)
    std::fprintf(r, "CSPM with %zu virtual points per end, at the ends: %.6g and %.6g\n", K, d_virtual.front(),
                 d_virtual.back());
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("fig3_second_derivative", [&] {
    // 1. Parameters (the defaults reproduce Fig. 3). x is dimensionless.
    const double a = 0, b = 1;     // the domain [a, b]
    long n = 21;                   // particles on [a, b], both ends included
    double h_ratio = 1.5;          // h / Δx, Δx = (x_N − x_1)/(N − 1) the mean spacing [-]
    std::string function = "paper";  // the field u (table above)
    long virtual_k = 0;            // virtual points per end (0: none, no cspm_virtual column)
    std::string weight = "absgrad";  // Eq. 12's symmetric weight: absgrad = |∂w/∂x|, kernel = w
    ex::EstimateFlags est;         // --kernel, --graded, --jitter, --seed (cubic, uniform)
    std::string output = "out/fig3_second_derivative.csv";
    ex::Cli cli("fig3_second_derivative",
                "Fig. 3: d2u/dx2 at the particles on [0, 1], SPH (Eq. 11) vs CSPM (Eq. 12) vs MSPH,\n"
                "against the exact derivative (the paper's u = (x - 0.5)^4 by default).\n"
                "Usage: fig3_second_derivative [options]");
    cli.integer("--n", n, 3, 10000000, "particles on [0, 1], both ends included");
    cli.real("--h-ratio", h_ratio, 0, 1000, "smoothing length h / dx, dx = 1 / (n - 1) the mean spacing", true);
    std::vector<std::string> names;
    for (const Field& f : fields) names.push_back(f.name);
    cli.choice("--function", function, names,
               "the field u: paper = (x - 0.5)^4 (Fig. 3), 100cos = 100 cos x, linear = 2 + 3x, "
               "quadratic = 1 - 2x + 3x^2, exp = e^x");
    est.add(cli);
    cli.integer("--virtual", virtual_k, 0, 1000,
                "virtual points per end at the end spacing, u taken from the --function formula "
                "(adds column cspm_virtual; they must cover the kernel's support: 3 for the cubic spline "
                "at a uniform h = 1.5 dx, 5 for the quintic)");
    cli.choice("--weight", weight, {"absgrad", "kernel"},
               "symmetric weight of Eq. 12: absgrad = |dw/dx| (the paper's, 0 at the ends), kernel = w");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);
    const sph::Kernel& kernel = est.K();
    const methods::Layout layout = est.layout(cli);  // refuses --graded with --jitter
    const Field& f = *std::find_if(std::begin(fields), std::end(fields),
                                   [&](const Field& g) { return function == g.name; });
    ex::Output out(output);  // opened now: a path that cannot be written fails before the work

    // 2. The particles and the data. h is the same at every particle (docs/paper.md conventions).
    const std::size_t N = std::size_t(n);
    const sph::Vec x = layout.on(a, b, N);
    const double h = h_ratio * sph::mean_spacing(x);
    const sph::Particles P(x, h, kernel);

    const std::size_t K = std::size_t(virtual_k);
    estimate(P, K, output);
    const sph::Weight S = weight == "kernel" ? sph::Weight::kernel : sph::Weight::absgrad;
    sph::Vec u(N);
    for (std::size_t I = 0; I < N; ++I) u[I] = f.u(x[I]);

    // 3. The three estimates at the particles, each the library's operator applied to u.
    const sph::Vec d_sph = sph::sph_dxx(P).apply(u);        // Eq. 11
    const sph::Vec d_cspm = sph::cspm_dxx(P, S).apply(u);   // Eq. 12 (with Eq. 10)
    const sph::Vec d_msph = msph_or_nan(P, u);              // reference [3]

    // 4. The paper's virtual points: K more particles beyond each end, continuing the end
    //    spacing. Their u comes from the formula, which is possible only because u is known
    //    outside [a, b]; Eq. 12 is built on the extended layout and read at the N originals.
    sph::Vec d_virtual;
    if (K > 0)
      d_virtual = ex::at_virtual(x, h, kernel, K, f.u, [S](const sph::Particles& Pv) { return sph::cspm_dxx(Pv, S); });

    // 5. Write one row per particle; print how far each estimate is from the exact u_xx, then
    //    what CSPM gives at the two ends.
    sph::Vec exact(N);
    for (std::size_t I = 0; I < N; ++I) exact[I] = f.u_xx(x[I]);
    std::vector<ex::Estimate> columns = {
        {"sph", "SPH (Eq. 11)", &d_sph}, {"cspm", "CSPM (Eq. 12)", &d_cspm}, {"msph", "MSPH", &d_msph}};
    if (K > 0) columns.push_back({"cspm_virtual", "CSPM, virtual K=" + std::to_string(K), &d_virtual});
    std::FILE* r = out.report();
    std::fprintf(r, "Fig. 3: d2u/dx2 of u = %s (--function %s), N = %zu, h = %g dx, kernel %s, %s layout, Eq. 12 weight %s",
                 f.u_text, f.name, N, h_ratio, kernel.name, layout.describe().c_str(), weight == "kernel" ? "w" : "|dw/dx|");
    std::fprintf(r, "; largest |error| against u_xx = %s\n", f.u_xx_text);
    const std::string path = ex::write_at_particles(out, x, exact, columns);
    ends(r, d_cspm, exact, K, d_virtual);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
