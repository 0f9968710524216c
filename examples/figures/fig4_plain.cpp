// fig4_plain — Fig. 4 of the paper (Sec. 5.1) in one plain file, on sph.hpp alone: a 1 GPa
// compressive pulse, 5.561 µs long, at the free end x = 0 of a steel bar fixed at x = L. CSPM's
// stress at mid-bar against the exact solution and the paper's modal check. Read it top to bottom
// beside the paper; examples/figures/fig4_stress_wave.cpp is the same run with flags, safety and
// speed, and tests/test_plain_programs.cpp checks that the two agree.
//
// Build and run:   make && ./examples/fig4_plain      (writes out/fig4_plain.csv; -o FILE to choose)
// Writes CSV:      t_us,sigma_cspm_GPa,sigma_modal_GPa,sigma_exact_GPa   (one row per step)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "sph.hpp"

// 1. The scene (Eq. 14–15, SI units) and the discretisation (the paper's).
const double E = 227e9, rho = 7800, L = 0.1;  // steel [Pa], [kg/m³]; the bar's length [m]
const double p0 = -1e9, T = 5.561e-6;         // the pulse: −1 GPa (compression) for 5.561 µs
const std::size_t n = 501;                    // particles on [0, L], both ends included
const double h_ratio = 1.2, cfl = 0.3;        // h/Δx, and Δt = 0.3 Δx/c
const double t_end = 150e-6, probe = 0.05;    // about 8 transits; the stress history at mid-bar
const int modes = 100;                        // fixed–free modes of the modal reference
const double c = std::sqrt(E / rho), pi = 3.14159265358979323846;

double p(double t) { return t >= 0 && t < T ? p0 : 0.0; }  // σ(0, t) (Eq. 14)

// 2. The exact stress by the method of images: the pulse travels at c, returns from the fixed
//    end x = L with its sign and from the free end x = 0 with the opposite sign:
//    σ(x, t) = Σ_{m≥0} (−1)^m [p(t − (2mL + x)/c) + p(t − (2(m+1)L − x)/c)].
double sigma_exact(double x, double t) {
  double sum = 0;
  for (long m = 0; (2 * m * L + x) / c <= t; ++m)
    sum += (m % 2 ? -1 : 1) * (p(t - (2 * m * L + x) / c) + p(t - (2 * (m + 1) * L - x) / c));
  return sum;
}

// The paper's check (SAP2000's modal superposition, here in closed form): fixed–free modes
// sin(k x), k = (2m − 1)π/(2L), ω = c k, each driven by the pulse through Duhamel's integral.
double sigma_modal(double x, double t) {
  if (t <= 0) return 0;
  const double t1 = std::min(t, T);
  double sum = 0;
  for (int m = 1; m <= modes; ++m) {
    const double k = (2 * m - 1) * pi / (2 * L), w = c * k;
    sum += 2 * p0 / (L * k) * std::sin(k * x) * (std::cos(w * (t - t1)) - std::cos(w * t));
  }
  return sum;
}

// 6. The CSV, whole to a new temporary, then moved into place once the summary is out (never half
//    a file); only a new file or a regular one of yours.
bool put_in_place(const std::string& path, const std::string& csv) {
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
    std::fprintf(stderr, "fig4_plain: cannot write '%s' (not new, nor a regular file of yours with one name; or '%s' is "
                 "there) or the summary (fig4_stress_wave -o writes the rest)\n", path.c_str(), tmp.c_str());
    return false;
  }
  return true;
}

int main(int argc, char** argv) {
  std::string path = "out/fig4_plain.csv";  // -o FILE (a name, not a flag)
  const std::string a1 = argc > 1 ? argv[1] : "";
  if (argc == 3 && a1 == "-o" && argv[2][0] && argv[2][0] != '-')
    path = argv[2];
  else if (argc != 1) {
    const bool help = a1 == "-h" || a1 == "--help";
    std::fprintf(help ? stdout : stderr, "%sfig4_plain [-o FILE]: Fig. 4 at the paper's parameters, CSV to FILE "
                 "(default out/fig4_plain.csv); fig4_stress_wave has the flags\n", help ? "" : ("bad argument '" + a1 + "'; usage: ").c_str());
    return help ? 0 : 2;
  }

  // 3. The particles and the two derivatives of Eq. 13, both Eq. 10 on the particles and their
  //    mirrors: σ odd about p(t) at x = 0 (the datum gL) and even at x = L; v even at x = 0 and
  //    odd about 0 at x = L (docs/paper.md, "Conventions").
  const sph::Vec x = sph::uniform_layout(0, L, n);
  const double dx = L / double(n - 1), h = h_ratio * dx, dt = cfl * dx / c;
  using sph::Reflect;
  const sph::Operator D_sigma = sph::assemble(sph::cspm_dx, x, h, sph::cubic, Reflect::odd, Reflect::even);
  const sph::Operator D_v = sph::assemble(sph::cspm_dx, x, h, sph::cubic, Reflect::even, Reflect::odd);

  // 4. March Eq. 13, v̇ = σ_,x/ρ and σ̇ = E v_,x, from rest by leapfrog (kick–drift–kick):
  //    v += ½Δt σ_,x/ρ;  σ += Δt E v_,x;  v += ½Δt σ_,x/ρ, with σ(0) = p(t) and v(L) = 0.
  sph::Vec v(n, 0), sigma(n, 0), rate(n);
  sigma[0] = p(0);
  std::size_t i = 0;  // the probe lies between particles i and i + 1
  while (i + 2 < n && x[i + 1] <= probe) ++i;
  const double theta = (probe - x[i]) / (x[i + 1] - x[i]);
  const std::size_t steps = std::size_t(std::floor(t_end / dt * (1 + 1e-12)));
  std::string csv = "t_us,sigma_cspm_GPa,sigma_modal_GPa,sigma_exact_GPa\n";
  double err = 0, err_modal = 0, norm = 0, max_probe = 0, max_bar = 0;
  for (std::size_t k = 0;; ++k) {
    const double t = double(k) * dt;
    // The stress at the probe against the exact and the modal solutions (the figure's curves).
    const double s = (1 - theta) * sigma[i] + theta * sigma[i + 1];
    const double s_exact = sigma_exact(probe, t), s_modal = sigma_modal(probe, t);
    err += std::abs(s - s_exact);
    err_modal += std::abs(s_modal - s_exact);
    norm += std::abs(s_exact);
    max_probe = std::max(max_probe, std::abs(s));
    for (double s_I : sigma) max_bar = std::max(max_bar, std::abs(s_I));
    char row[128];
    std::snprintf(row, sizeof row, "%.17g,%.17g,%.17g,%.17g\n", t * 1e6, s * 1e-9, s_modal * 1e-9, s_exact * 1e-9);
    csv += row;
    if (k == steps) break;

    D_sigma.apply(sigma, rate, p(t), 0);  // half kick
    for (std::size_t I = 0; I < n; ++I) v[I] += dt / 2 * rate[I] / rho;
    v[n - 1] = 0;
    D_v.apply(v, rate, 0, 0);  // drift
    for (std::size_t I = 0; I < n; ++I) sigma[I] += dt * E * rate[I];
    sigma[0] = p(t + dt);
    D_sigma.apply(sigma, rate, p(t + dt), 0);  // half kick
    for (std::size_t I = 0; I < n; ++I) v[I] += dt / 2 * rate[I] / rho;
    v[n - 1] = 0;
  }

  // 5. How far CSPM is from the exact answer (fig4_stress_wave prints the same numbers).
  std::printf("Fig. 4: stress at x = %g m, %zu particles, h = %g dx, c*dt/dx = %g, leapfrog, cspm with mirrors\n",
              probe, n, h_ratio, cfl);
  std::printf("  %zu steps to t = %.4g us (%.2f transits L/c)\n", steps, double(steps) * dt * 1e6,
              double(steps) * dt / (L / c));
  std::printf("  relative L1 error at the probe against the method of images (all steps):\n");
  std::printf("    cspm     %.4f\n    modal    %.4f  (%d modes)\n", err / norm, err_modal / norm, modes);
  std::printf("  largest |sigma| at the probe: %.4f GPa (exact %.4g); anywhere on the bar: %.4f GPa (exact %.4g, "
              "at the fixed end)\n", max_probe * 1e-9, std::abs(p0) * 1e-9, max_bar * 1e-9, 2 * std::abs(p0) * 1e-9);
  if (!put_in_place(path, csv)) return 2;  // 6. the CSV
  std::printf("wrote %s\n", path.c_str());
}
