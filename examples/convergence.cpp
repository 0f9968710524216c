// convergence — observed orders of accuracy under refinement, in the manner of deal.II's
// step-7 results tables: for each estimate, the error at each N, the ratio to the previous
// level and the observed order log2(ratio) (N − 1 doubles from level to level).
//
// Estimates of Figs. 2–3 at the particles, with h = h_ratio · Δx shrinking with Δx:
//   Fig. 2, u = 100 sin x on [0, π]:  Eq. 6 (sph), Eq. 10 (cspm), MSPH, Eq. 10 with virtual points;
//   Fig. 3, u = (x − 0.5)⁴ on [0, 1]: Eq. 11 (sph), Eq. 12 with |∂w/∂x| (cspm, the paper's) and
//                                     with w (cspm_kernel), MSPH, Eq. 12 with virtual points.
// Two regions are reported apart: "ends" (the two end particles) and "interior" (the
// particles whose support 2h does not reach an end). Taylor's argument predicts the orders:
// 2 in the interior for all (the symmetric sums cancel the odd terms); at the ends, Eq. 10
// keeps ½u_xx Σ r²W / Σ r W = O(h) (order 1), Eq. 12 is 0 or O(1) (order 0), SPH's truncated
// kernel loses a fixed fraction (order 0), MSPH keeps O(h) for u_xx and O(h²) for u_x.
//
// Sample runs:  ./examples/convergence
//               ./examples/convergence --h-ratio 2 --levels 7 -o out/convergence.csv
// Writes CSV:   figure,method,region,n,h_ratio,error,ratio,order
#include <cmath>
#include <cstdio>
#include <functional>

#include "common.hpp"
#include "sph.hpp"

namespace {

struct Estimate {
  std::string figure, method;
  // the estimate at the particles of layout x with smoothing length h
  std::function<sph::Vec(const sph::Vec& x, double h)> at;
  std::function<double(double)> exact;
};

const double pi = 3.14159265358979323846;

// Builds the operator on x extended by enough virtual points to cover 2h beyond each end,
// where u is known, and reads it back at the original particles.
sph::Vec on_virtual(const sph::Vec& x, double h, const std::function<double(double)>& u,
                    const std::function<sph::Operator(const sph::Particles&)>& op) {
  const std::size_t K = std::size_t(std::ceil(2 * h / (x[1] - x[0])));
  const sph::Particles P(sph::with_virtual(x, K), h);
  sph::Vec uv;
  for (double xj : P.x) uv.push_back(u(xj));
  const sph::Vec all = sph::apply(op(P), uv);
  return sph::Vec(all.begin() + long(K), all.begin() + long(K + x.size()));
}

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
  auto plain = [=](std::function<double(double)> u, std::function<sph::Operator(const sph::Particles&)> op) {
    return [=](const sph::Vec& x, double h) { return sph::apply(op(sph::Particles(x, h)), sample(x, u)); };
  };
  auto virt = [=](std::function<double(double)> u, std::function<sph::Operator(const sph::Particles&)> op) {
    return [=](const sph::Vec& x, double h) { return on_virtual(x, h, u, op); };
  };
  const auto cspm_abs = [](const sph::Particles& P) { return sph::cspm_dxx(P, sph::Weight::absgrad); };
  const auto cspm_ker = [](const sph::Particles& P) { return sph::cspm_dxx(P, sph::Weight::kernel); };
  const auto msph_x = [](const sph::Particles& P) { return sph::msph_dx_dxx(P).first; };
  const auto msph_xx = [](const sph::Particles& P) { return sph::msph_dx_dxx(P).second; };
  return {
      {"fig2", "sph", plain(u2, sph::sph_dx), u2_x},
      {"fig2", "cspm", plain(u2, sph::cspm_dx), u2_x},
      {"fig2", "msph", plain(u2, msph_x), u2_x},
      {"fig2", "cspm_virtual", virt(u2, sph::cspm_dx), u2_x},
      {"fig3", "sph", plain(u3, sph::sph_dxx), u3_xx},
      {"fig3", "cspm", plain(u3, cspm_abs), u3_xx},
      {"fig3", "cspm_kernel", plain(u3, cspm_ker), u3_xx},
      {"fig3", "msph", plain(u3, msph_xx), u3_xx},
      {"fig3", "cspm_virtual", virt(u3, cspm_abs), u3_xx},
  };
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("convergence", [&] {
    // 1. Parameters.
    double h_ratio = 1.5;  // h / Δx, the same at every level
    long n0 = 11;          // particles at the coarsest level (N − 1 doubles per level)
    long levels = 6;       // number of refinement levels
    std::string output = "out/convergence.csv";
    ex::Cli cli("convergence",
                "Observed orders of the estimates of Figs. 2-3 under refinement (ends and interior apart).\n"
                "Usage: convergence [options]");
    cli.real("--h-ratio", h_ratio, 0, 1000, "smoothing length h as a multiple of the spacing", true);
    cli.integer("--n0", n0, 3, 100000, "particles at the coarsest level");
    cli.integer("--levels", levels, 2, 14, "refinement levels");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);

    // 2. Each estimate at each level; errors at the two ends and in the interior.
    ex::Output out(output);
    out.line("figure,method,region,n,h_ratio,error,ratio,order");
    std::FILE* rep = out.report();
    std::fprintf(rep, "%-5s %-13s %-9s %8s %14s %9s %7s\n", "fig", "method", "region", "N", "max |error|",
                 "ratio", "order");
    for (const Estimate& est : estimates()) {
      double prev[2] = {0, 0};
      for (long level = 0; level < levels; ++level) {
        const std::size_t n = std::size_t((n0 - 1) << level) + 1;
        const double a = 0, b = est.figure == "fig2" ? pi : 1;
        const sph::Vec x = sph::uniform_layout(a, b, n);
        const double h = h_ratio * sph::mean_spacing(x);
        const sph::Vec got = est.at(x, h);
        double err[2] = {0, 0};  // [0] ends, [1] interior
        for (std::size_t I = 0; I < n; ++I) {
          const double e = std::abs(got[I] - est.exact(x[I]));
          if (I == 0 || I == n - 1) err[0] = std::max(err[0], e);
          else if (x[I] - a >= 2 * h && b - x[I] >= 2 * h) err[1] = std::max(err[1], e);
        }
        for (int r = 0; r < 2; ++r) {
          const char* region = r == 0 ? "ends" : "interior";
          const bool first = level == 0 || prev[r] == 0 || err[r] == 0;
          const double ratio = first ? NAN : prev[r] / err[r], order = first ? NAN : std::log2(ratio);
          out.row({double(n), h_ratio, err[r], ratio, order}, est.figure + "," + est.method + "," + region);
          std::fprintf(rep, "%-5s %-13s %-9s %8zu %14.6e %9.3f %7.2f\n", est.figure.c_str(), est.method.c_str(),
                       region, n, err[r], ratio, order);
          prev[r] = err[r];
        }
      }
    }
    const std::string path = out.commit();
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
