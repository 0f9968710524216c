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
// The scenes of Figs. 4–5, with their default parameters and N − 1 doubling:
//   Fig. 4 (bar, from N = 51): "probe", the relative L1 error of σ at mid-bar over the whole
//     history (the figure's measure), and at the last time the relative L1 error of σ over
//     the particles within 2h of an end ("near_ends") and over the rest ("interior"). The pulse
//     is discontinuous, so no method reaches order 2 here: expect about 0.4–0.5.
//   Fig. 5 (rod, from N = 11, both cases, ghost and paper ends): the largest |T − T_exact| at
//     t = 2 ms near the ends (within 2h) and in the interior. Expect 2, except the paper's
//     one-sided insulated end: order 1 (Eq. 10's O(h) slope error, times Eq. 12's O(1/h), is an
//     O(1) error in T_xx next to an end where nothing pins T).
//
// Sample runs:  ./examples/convergence
//               ./examples/convergence --h-ratio 2 --levels 7 -o out/convergence.csv
// Writes CSV:   figure,method,region,n,h_ratio,error,ratio,order (h_ratio 0: the scene's default)
#include <cmath>
#include <cstdio>
#include <functional>

#include "bar.hpp"
#include "common.hpp"
#include "rod.hpp"
#include "sph.hpp"

namespace {

struct Estimate {
  std::string figure, method;
  // the estimate at the particles of layout x with smoothing length h
  std::function<sph::Vec(const sph::Vec& x, double h)> at;
  std::function<double(double)> exact;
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
  auto plain = [=](std::function<double(double)> u, std::function<sph::Operator(const sph::Particles&)> op) {
    return [=](const sph::Vec& x, double h) { return sph::apply(op(sph::Particles(x, h)), sample(x, u)); };
  };
  auto virt = [=](std::function<double(double)> u, std::function<sph::Operator(const sph::Particles&)> op) {
    return [=](const sph::Vec& x, double h) {  // enough virtual points to cover 2h beyond each end
      return ex::at_virtual(x, h, std::size_t(std::ceil(2 * h / (x[1] - x[0]))), u, op);
    };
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


// The errors of one run, by region.
using Errors = std::vector<std::pair<std::string, double>>;

// Figs. 2–3: the largest error at the two end particles and in the interior (particles whose
// support does not reach an end).
Errors estimate_errors(const Estimate& est, std::size_t n, double h_ratio) {
  const double a = 0, b = est.figure == "fig2" ? pi : 1;
  const sph::Vec x = sph::uniform_layout(a, b, n);
  const double h = h_ratio * sph::mean_spacing(x);
  const sph::Vec got = est.at(x, h);
  double ends = 0, interior = 0;
  for (std::size_t I = 0; I < n; ++I) {
    const double e = std::abs(got[I] - est.exact(x[I]));
    if (I == 0 || I == n - 1) ends = std::max(ends, e);
    else if (x[I] - a >= 2 * h && b - x[I] >= 2 * h) interior = std::max(interior, e);
  }
  return {{"ends", ends}, {"interior", interior}};
}

// Fig. 4: the bar with its defaults at n particles.
Errors bar_errors(std::size_t n) {
  bar::Config cfg;
  cfg.n = n, cfg.modes = 0, cfg.snapshots = {cfg.t_end};
  const bar::Result R = bar::run(cfg);
  if (R.blew_up || R.snapshots.empty()) return {{"probe", INFINITY}};
  const bar::Snapshot& S = R.snapshots.back();
  const double h = cfg.h_ratio * bar::spacing(cfg);
  double near = 0, inner = 0, norm = 0;
  for (std::size_t I = 0; I < n; ++I) {
    const double exact = bar::sigma_images(cfg, R.x[I], S.t), e = std::abs(S.sigma[I] - exact);
    norm += std::abs(exact);
    (R.x[I] < 2 * h || cfg.L - R.x[I] < 2 * h ? near : inner) += e;
  }
  return {{"probe", R.l1}, {"near_ends", near / norm}, {"interior", inner / norm}};
}

// Fig. 5: the rod at n particles, largest error at t = 2 ms near the ends and inside.
Errors rod_errors(std::size_t n, rod::Case ends, rod::Boundary boundary) {
  rod::Config cfg;
  cfg.n = n, cfg.ends = ends, cfg.boundary = boundary, cfg.times = {2e-3};
  const rod::Result R = rod::run(cfg);
  if (R.blew_up) return {{"near_ends", INFINITY}, {"interior", INFINITY}};
  const rod::Profile& P = R.profiles.back();
  const double h = cfg.h_ratio * rod::spacing(cfg);
  double near = 0, inner = 0;
  for (std::size_t I = 0; I < n; ++I) {
    const double e = std::abs(P.T[I] - P.T_exact[I]);
    double& m = R.x[I] < 2 * h || cfg.L - R.x[I] < 2 * h ? near : inner;
    m = std::max(m, e);
  }
  return {{"near_ends", near}, {"interior", inner}};
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("convergence", [&] {
    // 1. Parameters.
    double h_ratio = 1.5;  // h / Δx, the same at every level
    long n0 = 11;          // particles at the coarsest level (N − 1 doubles per level)
    long levels = 6;       // number of refinement levels
    long scene_levels = 5;  // at most this many for the scenes of Figs. 4–5 (their cost grows fast)
    std::string output = "out/convergence.csv";
    ex::Cli cli("convergence",
                "Observed orders of the estimates of Figs. 2-3 under refinement (ends and interior apart).\n"
                "Usage: convergence [options]");
    cli.real("--h-ratio", h_ratio, 0, 1000, "smoothing length h as a multiple of the spacing", true);
    cli.integer("--n0", n0, 3, 100000, "particles at the coarsest level");
    cli.integer("--levels", levels, 2, 14, "refinement levels");
    cli.integer("--scene-levels", scene_levels, 0, 8, "refinement levels for the scenes of Figs. 4-5 (0: skip)");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);

    // 2. Every study: an estimate of Figs. 2–3 or a scene of Figs. 4–5, with its errors by
    //    region at each N. N − 1 doubles per level.
    struct Study {
      std::string figure, method;
      std::size_t n0;
      long levels;
      double h_ratio;  // written to the CSV; 0 for a scene: its own default
      std::function<Errors(std::size_t)> errors;
    };
    std::vector<Study> studies;
    for (const Estimate& est : estimates())
      studies.push_back({est.figure, est.method, std::size_t(n0), levels, h_ratio,
                         [est, h_ratio](std::size_t n) { return estimate_errors(est, n, h_ratio); }});
    using rod::Boundary, rod::Case;
    const long sl = std::min(levels, scene_levels);
    studies.push_back({"fig4", "cspm_ghost", 51, sl, 0, bar_errors});
    studies.push_back({"fig5a", "cspm_ghost", 11, sl, 0, [](std::size_t n) { return rod_errors(n, Case::both_hot, Boundary::ghost); }});
    studies.push_back({"fig5a", "cspm_paper", 11, sl, 0, [](std::size_t n) { return rod_errors(n, Case::both_hot, Boundary::paper); }});
    studies.push_back({"fig5b", "cspm_ghost", 11, sl, 0, [](std::size_t n) { return rod_errors(n, Case::insulated, Boundary::ghost); }});
    studies.push_back({"fig5b", "cspm_paper", 11, sl, 0, [](std::size_t n) { return rod_errors(n, Case::insulated, Boundary::paper); }});

    // 3. Run them: one CSV row per (study, region, N); one printed line per (study, region)
    //    with the errors at the coarsest and finest N and the observed order of each step.
    ex::Output out(output);
    out.line("figure,method,region,n,h_ratio,error,ratio,order");
    std::FILE* rep = out.report();
    std::fprintf(rep, "%-5s %-13s %-9s %6s %11s %6s %11s  observed orders log2(e_coarse / e_fine)\n", "fig",
                 "method", "region", "N", "error", "N", "error");
    for (const Study& st : studies) {
      std::vector<std::pair<std::string, std::vector<double>>> rows;  // region → error per level
      std::size_t n = st.n0;
      for (long level = 0; level < st.levels; ++level, n = 2 * n - 1) {
        const Errors E = st.errors(n);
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
      const std::size_t n_last = ((st.n0 - 1) << (st.levels - 1)) + 1;
      for (const auto& [region, errs] : rows) {
        std::fprintf(rep, "%-5s %-13s %-9s %6zu %11.4e %6zu %11.4e ", st.figure.c_str(), st.method.c_str(),
                     region.c_str(), st.n0, errs.front(), n_last, errs.back());
        for (std::size_t k = 1; k < errs.size(); ++k) std::fprintf(rep, " %5.2f", std::log2(errs[k - 1] / errs[k]));
        std::fprintf(rep, "\n");
      }
    }
    const std::string path = out.commit();
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
