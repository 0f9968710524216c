// fig5_heat — Fig. 5 of the paper: heat conduction in a rod of length L = 0.1, κ = k/(ρc) = 1,
// initially at T = 0. Fig. 5a (--case both-hot): both ends held at T = 1 (Eq. 16). Fig. 5b
// (--case insulated): T(0) = 1, the end x = L insulated, T_,x = 0 (Eq. 17). T_,xx from Eq. 12;
// the profiles at several times against the Fourier series of the exact solution. The scene
// itself (exact solution, the assembled system) is examples/rod.hpp.
//
// What to look at: the heat enters from the hot end(s) as an erfc-shaped front; with both
// ends hot the rod tends to T = 1 on the time scale L²/(π²κ) ≈ 1 ms; with one end insulated
// four times slower (4L²/(π²κ) ≈ 4 ms), the insulated end lagging. The largest error is at the
// first output time, where the front is steepest. --boundary paper converges at order 2 with
// both ends hot but only at order 1 when insulated (see tests/test_dynamics.cpp).
// Δt is --dt-factor times the largest stable forward-Euler step 2/ρ(κ·D2), ρ the spectral
// radius of the assembled operator; --dt-factor above 1 and --integrator leapfrog (Richardson's
// scheme, unstable for diffusion at any Δt) grow without bound and stop with exit status 3;
// both are warned about on standard error before the run (examples/stability checks the limit).
//
// Build and run:   make && ./examples/fig5_heat
// Sample runs:     ./examples/fig5_heat --case insulated --boundary paper -o out/fig5_paper.csv
//                  ./examples/fig5_heat --n 21 --times 0.001,0.01 -o -
//                  ./examples/fig5_heat --dt-factor 1.05     (stops: exit status 3)
// Writes CSV:      case,t,x,T,T_exact   (one row per case, output time and particle)
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common.hpp"
#include "rod.hpp"
#include "sph.hpp"

int main(int argc, char** argv) {
  return ex::run("fig5_heat", [&] {
    // 1. Parameters (κ, L and the end temperature are the paper's, in rod::Config).
    rod::Config cfg;
    std::string which = "both";               // both-hot | insulated | both
    long n = long(cfg.n);                     // particles on [0, L], both ends included
    double h_ratio = cfg.h_ratio;             // smoothing length h/Δx [-]
    std::vector<double> times = cfg.times;    // output times [s]; L²/κ = 0.01 s
    double dt_factor = cfg.dt_factor;         // Δt / (2/ρ(κ D2)) [-]
    std::string integrator = "euler", boundary = "ghost", weight = "absgrad", method = "cspm";
    std::string output = "out/fig5_heat.csv";
    ex::Cli cli("fig5_heat",
                "Fig. 5: heat conduction in a rod (Eq. 16, 17, Eq. 12) against the Fourier series.\n"
                "Usage: fig5_heat [options]");
    cli.choice("--case", which, {"both-hot", "insulated", "both"},
               "Fig. 5a (T = 1 at both ends), Fig. 5b (T(0) = 1, T_x(L) = 0), or both");
    cli.integer("--n", n, 3, 1000000, "particles on [0, L], both ends included");
    cli.real("--h-ratio", h_ratio, 0.5, 10, "smoothing length h / dx, dx = L / (n - 1)", true);
    cli.reals("--times", times, 0, 1e6, "output times [s]", true);
    cli.real("--dt-factor", dt_factor, 0, 100, "dt as a fraction of the largest stable Euler step 2/rho(kappa D2)", true);
    cli.choice("--integrator", integrator, {"euler", "symplectic", "leapfrog"},
               "forward Euler; symplectic = forward Euler for one field; leapfrog = Richardson's two-step scheme");
    cli.choice("--boundary", boundary, {"paper", "ghost"},
               "ends: one-sided sums and the slope in Eq. 12 (paper) or mirror particles");
    cli.choice("--weight", weight, {"absgrad", "kernel"}, "Eq. 12's symmetric weight: |dw/dx| (the paper's) or w");
    cli.choice("--method", method, {"cspm", "literal", "fd"},
               "T_xx: Eq. 12 built once, Eq. 12 summed over all J each step, the 3-point Laplacian");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);

    cfg.n = std::size_t(n), cfg.h_ratio = h_ratio, cfg.times = times, cfg.dt_factor = dt_factor;
    cfg.integrator = integrator == "leapfrog" ? sph::Integrator::leapfrog
                     : integrator == "symplectic" ? sph::Integrator::symplectic
                                                  : sph::Integrator::euler;
    cfg.boundary = boundary == "paper" ? rod::Boundary::paper : rod::Boundary::ghost;
    cfg.weight = weight == "kernel" ? sph::Weight::kernel : sph::Weight::absgrad;
    cfg.method = method == "literal" ? rod::Method::literal : method == "fd" ? rod::Method::fd : rod::Method::cspm;
    std::vector<std::pair<std::string, rod::Case>> cases;
    if (which != "insulated") cases.push_back({"both-hot", rod::Case::both_hot});
    if (which != "both-hot") cases.push_back({"insulated", rod::Case::insulated});

    // 2. March Eq. 16 for each case (the operator is built once inside rod::run); a run that
    //    grew stops the program before any file is written. A warning comes first when the step
    //    exceeds the predicted limit 2/ρ(κ D2) (--dt-factor > 1; ρ by power iteration on the
    //    assembled operator) or the integrator is Richardson's leapfrog, which has no stable step.
    std::vector<rod::Result> results;
    if (cfg.integrator == sph::Integrator::leapfrog)
      std::fprintf(stderr, "fig5_heat: warning: leapfrog (Richardson's two-step scheme) grows on diffusion for every "
                           "dt, so --dt-factor %g will too; use --integrator euler\n", cfg.dt_factor);
    for (const auto& [name, ends] : cases) {
      cfg.ends = ends;
      if (cfg.dt_factor > 1) {
        const double limit = rod::dt_stable(cfg);
        std::fprintf(stderr, "fig5_heat: warning: case %s: --dt-factor %g asks for dt = %.6g s, above the predicted "
                             "stability limit of forward Euler 2/rho(kappa D2) = %.6g s; expect growth\n",
                     name.c_str(), cfg.dt_factor, cfg.dt_factor * limit, limit);
      } else if (cfg.dt_factor > 0.99 && cfg.integrator != sph::Integrator::leapfrog) {
        std::fprintf(stderr, "fig5_heat: warning: case %s: --dt-factor %g is at the predicted limit, which power "
                             "iteration over-estimates by up to 0.3%%: the highest modes may grow slowly; use 0.99 or less\n",
                     name.c_str(), cfg.dt_factor);
      }
      results.push_back(rod::run(cfg));
      const rod::Result& R = results.back();
      if (R.blew_up) {
        std::fprintf(stderr,
                     "fig5_heat: case %s grew without bound at step %zu (t = %.4g s, dt = %.4g s): |T| above %g or not "
                     "finite.\nLikely cause: %s\n",
                     name.c_str(), R.blowup_step, R.blowup_time, R.dt, cfg.blowup * cfg.T_hot,
                     rod::blowup_cause(cfg).c_str());
        throw ex::Exit{3};
      }
    }

    // 3. The profiles, one row per case, time and particle.
    ex::Output out(output);
    out.line("case,t,x,T,T_exact");
    for (std::size_t k = 0; k < cases.size(); ++k)
      for (const rod::Profile& P : results[k].profiles)
        for (std::size_t I = 0; I < P.T.size(); ++I)
          out.row({P.t, results[k].x[I], P.T[I], P.T_exact[I]}, cases[k].first);
    const std::string path = out.commit();

    // 4. Summary: the largest error against the exact solution at each output time.
    std::FILE* r = out.report();
    std::fprintf(r, "Fig. 5: %zu particles, h = %g dx, %s weight, %s ends, %s, %s\n", cfg.n, cfg.h_ratio,
                 weight.c_str(), boundary.c_str(), integrator.c_str(), method.c_str());
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const rod::Result& R = results[k];
      std::fprintf(r, "  %s: dt = %.4g s = %g x the stable step 2/rho(kappa D2) = %.4g s; %zu steps\n",
                   cases[k].first.c_str(), R.dt, cfg.dt_factor, R.dt_stable, R.steps);
      std::fprintf(r, "    %12s %16s\n", "t [s]", "max |T - T_exact|");
      for (const rod::Profile& P : R.profiles) std::fprintf(r, "    %12g %16.4e\n", P.t, P.max_error);
    }
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
