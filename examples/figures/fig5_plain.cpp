// fig5_plain — Fig. 5 of the paper (Sec. 5.2) in one plain file, on sph.hpp alone: heat conduction
// in a rod of length L = 0.1, κ = k/(ρc) = 1, initially at T = 0; (a) both ends held at T = 1, (b)
// T(0) = 1 and the end x = L insulated. CSPM's T_,xx (Eq. 12), forward Euler, against the Fourier
// series. Read it top to bottom beside the paper; examples/figures/fig5_heat.cpp is the same run
// with flags, safety and more methods, and tests/test_plain_programs.cpp checks that they agree.
//
// Build and run:   make && ./examples/fig5_plain      (writes out/fig5_plain.csv; -o FILE to choose)
// Writes CSV:      case,t,x,T,T_exact   (one row per case, output time and particle)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "sph.hpp"

// 1. The scene (Eq. 16–17) and the discretisation (the paper's).
const double kappa = 1, L = 0.1, T_hot = 1;  // diffusivity [m²/s], length [m], the hot ends' T
const std::size_t n = 51;                    // particles on [0, L], both ends included
const double h_ratio = 1.5, dt_factor = 0.5;  // h/Δx; Δt as a fraction of the stable step
const std::vector<double> times = {1e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2};  // output times [s]
const double pi = 3.14159265358979323846;

// 2. The exact solution of a rod of length ℓ hot at both ends:
//    T/T_hot = 1 − Σ_{m odd} 4/(mπ) sin(mπx/ℓ) e^{−(mπ/ℓ)² κt}   (200 terms: enough for t ≥ 1e-4 s).
// The insulated rod of length L is half of a rod of length 2L hot at both ends.
double T_exact(bool insulated, double x, double t) {
  const double ell = insulated ? 2 * L : L;
  double sum = 0;
  const double a = pi * pi / (ell * ell) * kappa * t;
  for (int m = 1; m < 400; m += 2) sum += 4 / (m * pi) * std::sin(m * pi * x / ell) * std::exp(-a * m * m);
  return T_hot * (1 - sum);
}

// 3. κ T_,xx by Eq. 12 (the weight |∂w/∂x|) on the particles and their mirrors: T odd about
//    T_hot at a hot end, even at the insulated one (docs/paper.md, "Conventions"). Ṫ = κ T_,xx
//    (Eq. 16) is K applied to T with the ends' data, zero where T is prescribed.
struct Rod {
  bool insulated;
  sph::Operator K;
  void rate(const sph::Vec& T, sph::Vec& T_dot, double gL, double gR) const {
    K.apply(T, T_dot, gL, gR);
    T_dot[0] = 0;
    if (!insulated) T_dot[n - 1] = 0;
  }
};
Rod rod(const sph::Vec& x, double h, bool insulated) {
  const sph::Builder eq12 = [](const sph::Particles& P) { return sph::cspm_dxx(P, sph::Weight::absgrad); };
  return {insulated, sph::assemble(eq12, x, h, sph::cubic, sph::Reflect::odd, insulated ? sph::Reflect::even : sph::Reflect::odd)};
}

// 4. The stable step of forward Euler: Δt ≤ 2/ρ, ρ the spectral radius of κ T_,xx with zero
//    data, by power iteration (|λ|² from two products a step, averaged over the second half).
double stable_step(const Rod& R) {
  sph::Vec y(n), z(n), u(n);
  for (std::size_t I = 0; I < n; ++I) u[I] = std::sin(1.0 + 12.9898 * double(I));
  const auto zero_data = [&](sph::Vec w, sph::Vec& out) {  // the prescribed values carry no unknown
    w[0] = 0;
    if (!R.insulated) w[n - 1] = 0;
    R.rate(w, out, 0, 0);
  };
  double log_growth = 0;
  for (int k = 0; k < 500; ++k) {
    double nu = 0, nz = 0;
    for (double v : u) nu += v * v;
    zero_data(u, y);
    zero_data(y, z);
    for (double v : z) nz += v * v;
    if (k >= 250) log_growth += 0.5 * std::log(nz / nu);
    const double scale = 1 / std::sqrt(nz);
    for (std::size_t I = 0; I < n; ++I) u[I] = z[I] * scale;
  }
  return 2 / std::exp(log_growth / (2 * 250));
}

int main(int argc, char** argv) {
  std::string path = "out/fig5_plain.csv";  // -o FILE (a name, not a flag)
  const std::string a1 = argc > 1 ? argv[1] : "";
  if (argc == 3 && a1 == "-o" && argv[2][0] && argv[2][0] != '-')
    path = argv[2];
  else if (argc != 1) {
    const bool help = a1 == "-h" || a1 == "--help";
    std::fprintf(help ? stdout : stderr, "%sfig5_plain [-o FILE]: Fig. 5 at the paper's parameters, CSV to FILE "
                 "(default out/fig5_plain.csv); fig5_heat has the flags\n", help ? "" : ("bad argument '" + a1 + "'; usage: ").c_str());
    return help ? 0 : 2;
  }
  const sph::Vec x = sph::uniform_layout(0, L, n);
  const double h = h_ratio * L / double(n - 1);
  std::string csv = "case,t,x,T,T_exact\n", summary;
  for (const bool insulated : {false, true}) {
    const char* name = insulated ? "insulated" : "both-hot";
    const Rod R = rod(x, h, insulated);
    const double gR = insulated ? 0 : T_hot;  // the right end's datum: the slope 0, or T_hot
    const double dt_stable = stable_step(R), dt = dt_factor * dt_stable;

    // 5. March Eq. 16 by forward Euler, T += Δt Ṫ, from T = 0 (the hot ends at T_hot); the last
    //    step before each output time is shortened to land on it.
    sph::Vec T(n, 0), T_dot(n);
    T[0] = T_hot;
    if (!insulated) T[n - 1] = T_hot;
    double t = 0;
    std::size_t steps = 0;
    char line[160], row[160];
    std::snprintf(line, sizeof line, "  %s: dt = %.4g s = %g x the stable step 2/rho(kappa D2) = %.4g s; ", name, dt,
                  dt_factor, dt_stable);
    std::snprintf(row, sizeof row, "    %12s %16s\n", "t [s]", "max |T - T_exact|");
    std::string table = row;
    for (double t_out : times) {
      while (t < t_out) {
        const bool last = t_out - t <= dt * (1 + 1e-9);
        const double step = last ? t_out - t : dt;
        R.rate(T, T_dot, T_hot, gR);
        for (std::size_t I = 0; I < n; ++I) T[I] += step * T_dot[I];
        t = last ? t_out : t + step;
        ++steps;
      }
      // 6. The profile against the exact solution.
      double max_error = 0;
      for (std::size_t I = 0; I < n; ++I) {
        const double Te = T_exact(insulated, x[I], t);
        max_error = std::max(max_error, std::abs(T[I] - Te));
        std::snprintf(row, sizeof row, "%s,%.17g,%.17g,%.17g,%.17g\n", name, t, x[I], T[I], Te);
        csv += row;
      }
      std::snprintf(row, sizeof row, "    %12g %16.4e\n", t, max_error);
      table += row;
    }
    summary += line + std::to_string(steps) + " steps\n" + table;
  }
  // 7. How far CSPM is from the exact answer (fig5_heat prints the same numbers).
  std::printf("Fig. 5: %zu particles, h = %g dx, cubic kernel, |dw/dx| weight, mirror ends, euler, cspm\n%s", n,
              h_ratio, summary.c_str());
  // 8. The CSV, whole to a new temporary, then moved into place; a new file or a regular one of yours.
  std::error_code e;  // (a missing directory is made; a failure shows at the fopen)
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), e);
  const std::string tmp = path + ".tmp";
  std::FILE* old = std::filesystem::is_regular_file(path, e) ? std::fopen(path.c_str(), "r+") : nullptr;
  const bool replaceable = old ? std::fclose(old) == 0 && std::filesystem::hard_link_count(path, e) == 1
                                : !std::filesystem::exists(path, e);  // (ours to write, and its one name?)
  std::FILE* f = replaceable ? std::fopen(tmp.c_str(), "wx") : nullptr;  // (x: never another file of that name)
  const bool opened = f != nullptr, written = opened && std::fputs(csv.c_str(), f) >= 0;
  const bool closed = !opened || std::fclose(f) == 0;
  if (!written || !closed || std::fflush(stdout) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    if (opened) std::remove(tmp.c_str());
    std::fprintf(stderr, "fig5_plain: cannot write '%s' (not new, nor a regular file of yours with one name; or '%s' is "
                 "there) or the summary (fig5_heat -o writes the rest)\n", path.c_str(), tmp.c_str());
    return 2;
  }
  std::printf("wrote %s\n", path.c_str());
}
