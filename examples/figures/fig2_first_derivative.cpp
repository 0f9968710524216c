// fig2_first_derivative — Fig. 2 of the paper: the first derivative of u = 100 sin x on
// [0, π] from its values at N particles (both ends included), output at the particles:
// SPH (Eq. 6) against CSPM (Eq. 10), with MSPH (reference [3]), the summation-by-parts
// operator of examples/operators/sbp.hpp (sbp) and the exact derivative.
//
//   Eq. 6:  (∂u/∂x)_I ≈ −Σ_J u_J (∂w_IJ/∂x) Δx_J
//   Eq. 10: (∂u/∂x)_I = Σ_J (u_J − u_I) ∂w_IJ/∂x Δx_J / Σ_J (x_J − x_I) ∂w_IJ/∂x Δx_J
//   MSPH:   Eq. 8 to the quadratic term, weighted with ∂w/∂x and with w: two equations for
//           u_x and u_xx at each particle, solved together (exact for any quadratic u).
//
// What to look at: at the two end particles the kernel is cut in half, so SPH gives about
// half the slope; the particles within the support of an end are poor for SPH too, and a
// jittered layout (--jitter) spoils SPH inside as well. CSPM is exact for any linear u on
// any layout, ends included; what is left is Eq. 8's next term, ½ u_xx Σ r² W / Σ r W with
// r = x_J − x_I, W = ∂w_IJ/∂x Δx_J: zero inside a uniform layout (the sums are symmetric),
// but O(h) at an end, where every neighbour lies on one side. For the paper's 100 sin x,
// u_xx = −100 sin x vanishes at both ends and hides this first-order term: --function 100cos
// (u_xx = −100 at x = 0) shows it. MSPH removes it (exact for quadratics, ends included).
// sbp is the first derivative of operators/sbp.hpp that obeys summation by parts on any layout (what
// keeps the bar of Fig. 4 stable without mirrors); it is exact for linears too, ends included,
// and its column shows what that property costs or gains against cspm on the same layout.
// sbp2 obeys it too and is exact for quadratics at every particle, ends included, on any layout
// (second order where sbp is first on a jittered one); it needs three neighbours on each side,
// so below that h it is built at its own (methods::sbp2_h_ratio: 2.5 Δx, quintic 2) and its row says so.
// The fields of --function:
//   paper      u = 100 sin x        (Fig. 2)
//   100cos     u = 100 cos x        Eq. 10's first-order end error, not hidden by u_xx = 0
//   linear     u = 2 + 3x           u_x = 3: Eq. 10 and MSPH must give it to round-off at every
//                                   particle, ends included, on any layout (SPH does not)
//   quadratic  u = 1 − 2x + 3x²     u_x = −2 + 6x: MSPH must give it to round-off everywhere
//   exp        u = eˣ               no symmetry about either end to hide behind
// --virtual K adds the paper's "virtual points" beyond each end (column cspm_virtual): their
// u comes from the formula, so this needs u known beyond [0, π]. They must cover the kernel's
// support beyond the end, K·Δx_end ≥ κh (the outermost one has a half cell, so it must carry
// no weight): K = 3 for the cubic spline at the default h = 1.5 Δx (κh = 2h = 3 Δx), K = 5
// for the quintic (κh = 3h = 4.5 Δx). For 100 sin x on a uniform layout it
// leaves the end values exactly as they are (u is odd about both ends, so the virtual points
// only double both sums of Eq. 10 there) and brings the particles next to the ends to the
// accuracy of the middle.
// --kernel, --graded, --jitter/--seed choose the kernel and the layout (h stays h-ratio × the
// mean spacing); docs/paper.md states the conventions.
//
// Build and run:   make && ./examples/fig2_first_derivative
// Sample runs:     ./examples/fig2_first_derivative --n 41 --h-ratio 2 -o out/fig2_n41.csv
//                  ./examples/fig2_first_derivative --jitter 0.3 --seed 7 --virtual 3 -o - | head
//                  ./examples/fig2_first_derivative --function 100cos --kernel quintic
// Writes CSV:      x,exact,sph,cspm,msph,sbp,sbp2               (one row per particle)
//                  x,exact,sph,cspm,msph,sbp,sbp2,cspm_virtual  (with --virtual K, K > 0)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "examples/support/band_width.hpp"
#include "examples/support/estimate.hpp"
#include "examples/figures/at_particles.hpp"
#include "examples/operators/layout.hpp"
#include "examples/operators/by_name.hpp"
#include "sph.hpp"

namespace {

// The fields of --function on [0, π] (x in radians), each with its exact first derivative.
struct Field {
  const char* name;         // the --function value
  const char* u_text;       // u(x), as printed
  const char* u_x_text;     // its derivative, as printed
  double (*u)(double);
  double (*u_x)(double);
};
const Field fields[] = {
    {"paper", "100 sin x", "100 cos x", [](double x) { return 100 * std::sin(x); },
     [](double x) { return 100 * std::cos(x); }},
    {"100cos", "100 cos x", "-100 sin x", [](double x) { return 100 * std::cos(x); },
     [](double x) { return -100 * std::sin(x); }},
    {"linear", "2 + 3x", "3", [](double x) { return 2 + 3 * x; }, [](double) { return 3.0; }},
    {"quadratic", "1 - 2x + 3x^2", "-2 + 6x", [](double x) { return 1 - 2 * x + 3 * x * x; },
     [](double x) { return -2 + 6 * x; }},
    {"exp", "e^x", "e^x", [](double x) { return std::exp(x); }, [](double x) { return std::exp(x); }},
};


// The work, estimated before any operator is built: every operator has the band width W of the
// widest row (neighbours ≈ 2·support·h/Δx + 1), 8 B a coefficient; MSPH holds four of them at
// once (its two operators, returned as a pair). The kernel sums are about 16 N (W + 20) for the
// four estimates and their applications. SBP's and SBP2's construction (one after the other, at
// the run's h; sbp2 at its own when that is wider) is counted by methods::sbp_build_cost: its
// normal matrix grows as (h/Δx)³ a particle, the most of any estimate from h = 3 Δx or so.
void estimate(const sph::Particles& P, const methods::Layout& layout, double h_ratio, std::size_t K,
              const std::string& output) {
  const double W = double(ex::band_width(P)), rows = double(P.size()), Nv = double(P.size() + 2 * K);
  const double sums = 16 * rows * (W + 20) + (K > 0 ? 4 * Nv * (W + 20) : 0);
  const ex::BuildCost sbp = methods::sbp_build_cost(layout, P.size(), h_ratio, P.K, 1),
                           sbp2 = methods::sbp_build_cost(layout, P.size(), std::max(h_ratio, methods::sbp2_h_ratio(P.K)), P.K, 2);
  const double held = std::max({4 * ex::operator_bytes(rows, W), sbp.bytes, sbp2.bytes});  // one estimate at a time
  ex::Work(sums, rows, K > 0 ? 8 : 7, held + 200 * rows)  // + positions, cells, u, the columns
      .counted_in("kernel sums").ns_each(5).no_progress_flag()
      .plus(sbp.seconds + sbp2.seconds, "building sbp and sbp2")
      .check("fig2_first_derivative", output);
}

// MSPH needs two neighbours at every particle (h/Δx > 1 on a uniform layout), SBP a connected
// neighbour graph; below that a column is nan, and the run says so instead of failing the other
// estimates.
sph::Vec or_nan(const char* column, const sph::Vec& u, const std::function<sph::Operator()>& build) {
  try {
    return build().apply(u);
  } catch (const std::invalid_argument& e) {
    const std::string why = e.what(), flag = why.find("larger h") != std::string::npos ? " (h is set by --h-ratio)" : "";
    std::fprintf(stderr, "fig2_first_derivative: note: column %s is nan: %s%s\n", column, why.c_str(), flag.c_str());
    return sph::Vec(u.size(), NAN);
  }
}

// sbp2 (exact for quadratics) needs three neighbours on each side: below that it is built at its
// own h (methods::sbp2_h_ratio) into h2, and its row in the table says so.
sph::Vec sbp2_or_wider(const sph::Particles& P, const sph::Vec& u, double& h2) {
  h2 = P.h;
  try {
    return methods::sbp2_dx(P).apply(u);
  } catch (const std::invalid_argument&) {
    h2 = std::max(P.h, methods::sbp2_h_ratio(P.K) * sph::mean_spacing(P.x));
    return or_nan("sbp2", u, [&] { return methods::sbp2_dx(sph::Particles(P.x, h2, P.K)); });
  }
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("fig2_first_derivative", [&] {
    // 1. Parameters (the defaults reproduce Fig. 2). x is dimensionless (radians).
    const double pi = 3.14159265358979323846;
    const double a = 0, b = pi;  // the domain [a, b]
    long n = 21;                 // particles on [a, b], both ends included
    double h_ratio = 1.5;        // h / Δx, Δx = (x_N − x_1)/(N − 1) the mean spacing [-]
    std::string function = "paper";  // the field u (table above)
    long virtual_k = 0;          // virtual points per end (0: none, no cspm_virtual column)
    ex::EstimateFlags est;       // --kernel, --graded, --jitter, --seed (cubic, uniform)
    std::string output = "out/fig2_first_derivative.csv";
    ex::Cli cli("fig2_first_derivative",
                "Fig. 2: du/dx at the particles on [0, pi], SPH (Eq. 6) vs CSPM (Eq. 10) vs MSPH vs SBP,\n"
                "against the exact derivative (the paper's u = 100 sin x by default).\n"
                "Usage: fig2_first_derivative [options]");
    cli.integer("--n", n, 3, 10000000, "particles on [0, pi], both ends included");
    cli.real("--h-ratio", h_ratio, 0, 1000, "smoothing length h / dx, dx = pi / (n - 1) the mean spacing", true);
    std::vector<std::string> names;
    for (const Field& f : fields) names.push_back(f.name);
    cli.choice("--function", function, names,
               "the field u: paper = 100 sin x (Fig. 2), 100cos = 100 cos x, linear = 2 + 3x, "
               "quadratic = 1 - 2x + 3x^2, exp = e^x");
    est.add(cli);
    cli.integer("--virtual", virtual_k, 0, 1000,
                "virtual points per end at the end spacing, u taken from the --function formula "
                "(adds column cspm_virtual; they must cover the kernel's support: 3 for the cubic spline "
                "at a uniform h = 1.5 dx, 5 for the quintic)");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);
    const sph::Kernel& kernel = est.K();
    const methods::Layout layout = est.layout(cli);
    const Field& f = *std::find_if(std::begin(fields), std::end(fields),
                                   [&](const Field& g) { return function == g.name; });
    ex::Output out(output);  // opened now: a path that cannot be written fails before the work

    // 2. The particles and the data. h is the same at every particle (docs/paper.md conventions).
    const std::size_t N = std::size_t(n);
    const sph::Vec x = layout.on(a, b, N);
    const double h = h_ratio * sph::mean_spacing(x);
    const sph::Particles P(x, h, kernel);

    const std::size_t K = std::size_t(virtual_k);
    estimate(P, layout, h_ratio, K, output);
    sph::Vec u(N);
    for (std::size_t I = 0; I < N; ++I) u[I] = f.u(x[I]);

    // 3. The estimates at the particles, each an operator applied to u.
    const sph::Vec d_sph = sph::sph_dx(P).apply(u);    // Eq. 6
    const sph::Vec d_cspm = sph::cspm_dx(P).apply(u);  // Eq. 10
    const sph::Vec d_msph = or_nan("msph", u, [&] { return sph::msph_dx_dxx(P).first; });  // reference [3]
    const sph::Vec d_sbp = or_nan("sbp", u, [&] { return methods::sbp_dx(P); });            // operators/sbp.hpp
    double h2;  // sbp2's h
    const sph::Vec d_sbp2 = sbp2_or_wider(P, u, h2);

    // 4. The paper's virtual points: K more particles beyond each end, continuing the end
    //    spacing. Their u comes from the formula, which is possible only because u is known
    //    outside [a, b]; Eq. 10 is built on the extended layout and read at the N originals.
    sph::Vec d_virtual;
    if (K > 0) d_virtual = ex::at_virtual(x, h, kernel, K, f.u, [](const sph::Particles& Pv) { return sph::cspm_dx(Pv); });

    // 5. Write one row per particle; print how far each estimate is from the exact u_x.
    sph::Vec exact(N);
    for (std::size_t I = 0; I < N; ++I) exact[I] = f.u_x(x[I]);
    std::vector<ex::Estimate> columns = {{"sph", "SPH (Eq. 6)", &d_sph},
                                         {"cspm", "CSPM (Eq. 10)", &d_cspm},
                                         {"msph", "MSPH", &d_msph},
                                         {"sbp", "SBP", &d_sbp},
                                         {"sbp2", h2 == h ? "SBP2" : "SBP2, h = " + ex::fmt(h2 / sph::mean_spacing(x), 3) + " dx", &d_sbp2}};
    if (K > 0) columns.push_back({"cspm_virtual", "CSPM, virtual K=" + std::to_string(K), &d_virtual});
    std::fprintf(out.report(), "Fig. 2: du/dx of u = %s (--function %s), N = %zu, h = %g dx, kernel %s, %s layout", f.u_text,
                 f.name, N, h_ratio, kernel.name, layout.describe().c_str());
    std::fprintf(out.report(), "; largest |error| against u_x = %s\n", f.u_x_text);
    const std::string path = ex::write_at_particles(out, x, exact, columns);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
