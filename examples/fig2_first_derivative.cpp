// fig2_first_derivative — Fig. 2 of the paper: the first derivative of u = 100 sin x on
// [0, π] from its values at N particles (both ends included), output at the particles:
// SPH (Eq. 6) against CSPM (Eq. 10), with MSPH (reference [3]) and the exact u_x = 100 cos x.
//
//   Eq. 6:  (∂u/∂x)_I ≈ −Σ_J u_J (∂w_IJ/∂x) Δx_J
//   Eq. 10: (∂u/∂x)_I = Σ_J (u_J − u_I) ∂w_IJ/∂x Δx_J / Σ_J (x_J − x_I) ∂w_IJ/∂x Δx_J
//
// What to look at: at the two end particles the kernel is cut in half, so SPH gives about
// half the slope (48.94 instead of ±100 with the defaults, an error of 51 % of max|u_x|),
// while CSPM, exact for any linear u on any layout, gives 99.10 (0.9 %, as in the middle).
// The second particle, still within 2h of the end, is poor for SPH too (86.83 instead of
// 98.77, 12 %; CSPM 96.96, 1.8 %); in the middle SPH is 2.1 % low and CSPM 0.9 %.
// --jitter 0.3 moves the interior particles: SPH's worst error inside grows to 44 %, CSPM's
// stays at 2 %. --virtual K adds the paper's "virtual points" beyond each end (column
// cspm_virtual): their u comes from the formula, so this needs u known beyond [0, π]; K
// must reach past 2h (K = 3 for the default h = 1.5 Δx: the outermost virtual point has a
// half cell). Here it leaves the end values exactly as they are (u = 100 sin x is odd
// about both ends, so the virtual points only double both sums of Eq. 10 there) and
// brings the second particle to the accuracy of the middle (error 1.8 % → 0.9 %).
//
// Build and run:   make && ./examples/fig2_first_derivative
// Sample runs:     ./examples/fig2_first_derivative --n 41 --h-ratio 2 -o out/fig2_n41.csv
//                  ./examples/fig2_first_derivative --jitter 0.3 --seed 7 --virtual 3 -o - | head
// Writes CSV:      x,exact,sph,cspm,msph             (one row per particle)
//                  x,exact,sph,cspm,msph,cspm_virtual  (with --virtual K, K > 0)
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common.hpp"
#include "sph.hpp"

int main(int argc, char** argv) {
  return ex::run("fig2_first_derivative", [&] {
    // 1. Parameters (the defaults reproduce Fig. 2). x is dimensionless (radians).
    const double pi = 3.14159265358979323846;
    const double a = 0, b = pi;  // the domain [a, b]
    long n = 21;                 // particles on [a, b], both ends included
    double h_ratio = 1.5;        // h / Δx, Δx = (x_N − x_1)/(N − 1) the mean spacing [-]
    double jitter = 0;           // interior points moved by up to ±jitter·Δx [-], in [0, 0.5)
    long seed = 1;               // seed of the jitter (the same seed gives the same layout)
    long virtual_k = 0;          // virtual points per end (0: none, no cspm_virtual column)
    std::string output = "out/fig2_first_derivative.csv";
    ex::Cli cli("fig2_first_derivative",
                "Fig. 2: du/dx of u = 100 sin x on [0, pi] at the particles, SPH (Eq. 6) vs\n"
                "CSPM (Eq. 10) vs MSPH, against the exact 100 cos x.\n"
                "Usage: fig2_first_derivative [options]");
    cli.integer("--n", n, 3, 10000000, "particles on [0, pi], both ends included");
    cli.real("--h-ratio", h_ratio, 0, 1000, "smoothing length h / dx, dx = pi / (n - 1) the mean spacing", true);
    cli.real("--jitter", jitter, 0, 0.5, "move each interior particle by up to +-X mean spacings", false, true);
    cli.integer("--seed", seed, 0, 2147483647, "seed of --jitter");
    cli.integer("--virtual", virtual_k, 0, 1000,
                "virtual points per end at the end spacing, u = 100 sin x taken from the formula "
                "(adds column cspm_virtual; they must span 2h and one more: 3 for a uniform h = 1.5 dx)");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);

    // 2. The particles and the data. h is the same at every particle (PAPER.md conventions).
    const auto u = [](double x) { return 100 * std::sin(x); };
    const auto u_x = [](double x) { return 100 * std::cos(x); };
    const std::size_t N = std::size_t(n);
    const sph::Vec x = jitter > 0 ? sph::jittered_layout(a, b, N, jitter, unsigned(seed))
                                  : sph::uniform_layout(a, b, N);
    const double h = h_ratio * sph::mean_spacing(x);
    const sph::Particles P(x, h);
    sph::Vec ux(N);
    for (std::size_t I = 0; I < N; ++I) ux[I] = u(x[I]);

    // 3. The three estimates at the particles, each the library's operator applied to u.
    const sph::Vec d_sph = sph::apply(sph::sph_dx(P), ux);           // Eq. 6
    const sph::Vec d_cspm = sph::apply(sph::cspm_dx(P), ux);         // Eq. 10
    // MSPH needs two neighbours at every particle (h/Δx > 1 on a uniform layout); below that its
    // column is nan, and the run says so instead of failing the other estimates.
    sph::Vec d_msph;
    try {
      d_msph = sph::apply(sph::msph_dx_dxx(P).first, ux);  // reference [3]
    } catch (const std::invalid_argument& e) {
      d_msph.assign(N, NAN);
      std::fprintf(stderr, "fig2_first_derivative: note: column msph is nan: %s\n", e.what());
    }

    // 4. The paper's virtual points: K more particles beyond each end, continuing the end
    //    spacing. Their u comes from the formula, which is possible only because u is known
    //    outside [a, b]; Eq. 10 is built on the extended layout and read at the N originals.
    const std::size_t K = std::size_t(virtual_k);
    sph::Vec d_virtual;
    if (K > 0) d_virtual = ex::at_virtual(x, h, K, u, [](const sph::Particles& Pv) { return sph::cspm_dx(Pv); });

    // 5. Write one row per particle; print how far each estimate is from 100 cos x.
    sph::Vec exact(N);
    for (std::size_t I = 0; I < N; ++I) exact[I] = u_x(x[I]);
    std::vector<ex::Estimate> columns = {
        {"sph", "SPH (Eq. 6)", &d_sph}, {"cspm", "CSPM (Eq. 10)", &d_cspm}, {"msph", "MSPH", &d_msph}};
    if (K > 0) columns.push_back({"cspm_virtual", "CSPM, virtual K=" + std::to_string(K), &d_virtual});
    ex::Output out(output);
    std::fprintf(out.report(), "Fig. 2: du/dx of u = 100 sin x, N = %zu, h = %g dx", N, h_ratio);
    if (jitter > 0) std::fprintf(out.report(), ", jitter %g (seed %ld)", jitter, seed);
    std::fprintf(out.report(), "; largest |error| against 100 cos x\n");
    const std::string path = ex::write_at_particles(out, x, exact, columns);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
