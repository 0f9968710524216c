// fig3_second_derivative — Fig. 3 of the paper: the second derivative of u = (x − 0.5)⁴ on
// [0, 1] from its values at N = 21 particles (both ends included), output at the particles:
// SPH (Eq. 11) against CSPM (Eq. 12), with MSPH (reference [3]) and the exact 12 (x − 0.5)².
//
//   Eq. 11: (∂²u/∂x²)_I ≈ Σ_J u_J (∂²w_IJ/∂x²) Δx_J
//   Eq. 12: (∂²u/∂x²)_I = [Σ_J (u_J − u_I) S_IJ Δx_J − (∂u/∂x)_I Σ_J (x_J − x_I) S_IJ Δx_J]
//                         / [½ Σ_J (x_J − x_I)² S_IJ Δx_J],   (∂u/∂x)_I from Eq. 10,
//           S_IJ = |∂w_IJ/∂x| (--weight absgrad, the paper's) or w_IJ (--weight kernel).
//
// What to look at: the paper's artifact. With S = |∂w/∂x| CSPM is exactly 0 (to round-off)
// at both end particles, where the exact value is 3: every neighbour lies on one side, so
// S = ∓∂w/∂x there and the first sum of Eq. 12 equals Eq. 10's (∂u/∂x)_I times the second;
// the numerator cancels whatever u is. CSPM is also poor at the second particle (1.53
// instead of 2.43); in the middle it is the exact value + 0.0136 (the x⁴ term of Eq. 8's
// remainder). SPH is far off at the ends (−5.38), next to them (−8.53), and in the middle
// too (0.30 instead of 0.75 at x = 0.25). MSPH (column msph), which solves for u_x and
// u_xx together, is the remedy shown by default: 2.435 at the ends (first order: 2.71,
// 2.85, 2.93 with --n 41, 81, 161) and within 0.0103 of the exact values inside.
// The other switches, with the defaults otherwise:
//   --virtual K  the paper's virtual points, K per end at the end spacing (column
//                cspm_virtual); their u comes from the formula, which needs u known beyond
//                [0, 1]. K must reach past 2h and one more (the outermost virtual point has
//                a half cell): end error 1.10 with K = 1, 0.077 with K = 2, 0.0136 with
//                K = 3, the accuracy of the middle.
//   --weight kernel  S = w: the numerator no longer cancels, but the end value is wrong, and
//                stays wrong as N grows: −0.38 (−0.42, −0.45, −0.46 with --n 41, 81, 161):
//                the one-sided error of Eq. 10's u_x is of the same order as u_xx's term.
//   --graded     the paper's "finer spacing near the boundary" (sph::graded_layout, β = 0.5:
//                end spacing 0.56 Δx at N = 21, → 0.5 Δx as N grows; middle 1.29 Δx), h still
//                h-ratio × the mean Δx. It does NOT remove the zero: the end particle is still
//                one-sided, so Eq. 12 with |∂w/∂x| is still exactly 0 there. With the same h
//                the zone of bad values (a width 2h in x) does not shrink; it holds more
//                particles, and the second one is worse (0.47 instead of 2.67). Only with h
//                reduced along with the spacing, --graded --h-ratio 0.75 (h = 1.34 end
//                spacings), the zone halves: errors 0.72 at x = 0.028 and 0.021 at x = 0.062
//                (uniform: 0.90 at x = 0.05, 0.050 at x = 0.1), while SPH gets much worse (h is
//                below the middle spacing). Virtual points continue the fine end spacing, so
//                they need K = 6 with --h-ratio 1.5, K = 3 with 0.75.
//   --jitter and --graded are not combined: the library jitters a uniform layout only.
//
// Build and run:   make && ./examples/fig3_second_derivative
// Sample runs:     ./examples/fig3_second_derivative --virtual 3 -o out/fig3_virtual.csv
//                  ./examples/fig3_second_derivative --weight kernel --graded -o - | head
// Writes CSV:      x,exact,sph,cspm,msph             (one row per particle)
//                  x,exact,sph,cspm,msph,cspm_virtual  (with --virtual K, K > 0)
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common.hpp"
#include "sph.hpp"

int main(int argc, char** argv) {
  return ex::run("fig3_second_derivative", [&] {
    // 1. Parameters (the defaults reproduce Fig. 3). x is dimensionless.
    const double a = 0, b = 1;     // the domain [a, b]
    long n = 21;                   // particles on [a, b], both ends included
    double h_ratio = 1.5;          // h / Δx, Δx = (x_N − x_1)/(N − 1) the mean spacing [-]
    double jitter = 0;             // interior points moved by up to ±jitter·Δx [-], in [0, 0.5)
    long seed = 1;                 // seed of the jitter (the same seed gives the same layout)
    long virtual_k = 0;            // virtual points per end (0: none, no cspm_virtual column)
    std::string weight = "absgrad";  // Eq. 12's symmetric weight: absgrad = |∂w/∂x|, kernel = w
    bool graded = false;           // finer spacing near the ends (sph::graded_layout, β = 0.5)
    std::string output = "out/fig3_second_derivative.csv";
    ex::Cli cli("fig3_second_derivative",
                "Fig. 3: d2u/dx2 of u = (x - 0.5)^4 on [0, 1] at the particles, SPH (Eq. 11) vs\n"
                "CSPM (Eq. 12) vs MSPH, against the exact 12 (x - 0.5)^2.\n"
                "Usage: fig3_second_derivative [options]");
    cli.integer("--n", n, 3, 10000000, "particles on [0, 1], both ends included");
    cli.real("--h-ratio", h_ratio, 0, 1000, "smoothing length h / dx, dx = 1 / (n - 1) the mean spacing", true);
    cli.real("--jitter", jitter, 0, 0.5,
             "move each interior particle by up to +-X mean spacings; not with --graded", false, true);
    cli.integer("--seed", seed, 0, 2147483647, "seed of --jitter");
    cli.integer("--virtual", virtual_k, 0, 1000,
                "virtual points per end at the end spacing, u = (x - 0.5)^4 taken from the formula "
                "(adds column cspm_virtual; they must span 2h and one more: 3 for a uniform h = 1.5 dx)");
    cli.choice("--weight", weight, {"absgrad", "kernel"},
               "symmetric weight of Eq. 12: absgrad = |dw/dx| (the paper's, 0 at the ends), kernel = w");
    cli.flag("--graded", graded,
             "finer spacing near the ends: x = xi/2 + (1 - cos(pi xi))/4, xi uniform (end spacing "
             "about dx/2; h stays h-ratio * dx, try --h-ratio 0.75); the end particle stays one-sided, so "
             "CSPM with absgrad is still 0 there; not with --jitter");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);
    // The library jitters only a uniform layout; a jittered graded layout would be a third
    // experiment that the paper does not make, so the two stay separate.
    if (graded && jitter > 0) cli.error("--graded and --jitter cannot be combined (choose one layout)");

    // 2. The particles and the data. h is the same at every particle (PAPER.md conventions).
    const auto u = [](double x) { return std::pow(x - 0.5, 4); };
    const auto u_xx = [](double x) { return 12 * (x - 0.5) * (x - 0.5); };
    const std::size_t N = std::size_t(n);
    const sph::Vec x = graded       ? sph::graded_layout(a, b, N)
                       : jitter > 0 ? sph::jittered_layout(a, b, N, jitter, unsigned(seed))
                                    : sph::uniform_layout(a, b, N);
    const double h = h_ratio * sph::mean_spacing(x);
    const sph::Particles P(x, h);
    const sph::Weight S = weight == "kernel" ? sph::Weight::kernel : sph::Weight::absgrad;
    sph::Vec ux(N);
    for (std::size_t I = 0; I < N; ++I) ux[I] = u(x[I]);

    // 3. The three estimates at the particles, each the library's operator applied to u.
    const sph::Vec d_sph = sph::apply(sph::sph_dxx(P), ux);              // Eq. 11
    const sph::Vec d_cspm = sph::apply(sph::cspm_dxx(P, S), ux);         // Eq. 12 (with Eq. 10)
    // MSPH needs two neighbours at every particle (h/Δx > 1 on a uniform layout); below that its
    // column is nan, and the run says so instead of failing the other estimates.
    sph::Vec d_msph;
    try {
      d_msph = sph::apply(sph::msph_dx_dxx(P).second, ux);  // reference [3]
    } catch (const std::invalid_argument& e) {
      d_msph.assign(N, NAN);
      std::fprintf(stderr, "fig3_second_derivative: note: column msph is nan: %s\n", e.what());
    }

    // 4. The paper's virtual points: K more particles beyond each end, continuing the end
    //    spacing. Their u comes from the formula, which is possible only because u is known
    //    outside [a, b]; Eq. 12 is built on the extended layout and read at the N originals.
    const std::size_t K = std::size_t(virtual_k);
    sph::Vec d_virtual;
    if (K > 0) d_virtual = ex::at_virtual(x, h, K, u, [S](const sph::Particles& Pv) { return sph::cspm_dxx(Pv, S); });

    // 5. Write one row per particle; print how far each estimate is from 12 (x − 0.5)², then
    //    the value CSPM gives at the two ends (the paper's zero with absgrad).
    sph::Vec exact(N);
    for (std::size_t I = 0; I < N; ++I) exact[I] = u_xx(x[I]);
    std::vector<ex::Estimate> columns = {
        {"sph", "SPH (Eq. 11)", &d_sph}, {"cspm", "CSPM (Eq. 12)", &d_cspm}, {"msph", "MSPH", &d_msph}};
    if (K > 0) columns.push_back({"cspm_virtual", "CSPM, virtual K=" + std::to_string(K), &d_virtual});
    ex::Output out(output);
    std::FILE* r = out.report();
    std::fprintf(r, "Fig. 3: d2u/dx2 of u = (x - 0.5)^4, N = %zu%s, h = %g dx, Eq. 12 weight %s", N,
                 graded ? " (graded)" : "", h_ratio, weight == "kernel" ? "w" : "|dw/dx|");
    if (jitter > 0) std::fprintf(r, ", jitter %g (seed %ld)", jitter, seed);
    std::fprintf(r, "; largest |error| against 12 (x - 0.5)^2\n");
    const std::string path = ex::write_at_particles(out, x, exact, columns);
    double scale = 0;
    for (double e : exact) scale = std::max(scale, std::abs(e));
    const double c0 = d_cspm.front(), c1 = d_cspm.back();
    const bool zero = std::max(std::abs(c0), std::abs(c1)) <= 1e-9 * scale;
    std::fprintf(r, "CSPM at the ends: %.3g and %.3g (exact %.6g and %.6g)%s\n", c0, c1, u_xx(x.front()),
                 u_xx(x.back()),
                 zero ? ": 0 to round-off, Eq. 12 with |dw/dx| cancels on a one-sided end; "
                        "remedies: column msph, or --virtual K"
                      : "");
    if (K > 0)
      std::fprintf(r, "CSPM with %zu virtual points per end, at the ends: %.6g and %.6g\n", K, d_virtual.front(),
                   d_virtual.back());
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
