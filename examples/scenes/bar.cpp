// bar.cpp — the compiled part of the bar of Fig. 4 (examples/scenes/bar.hpp): System's members
// (declared in bar_scene.hpp) and run() (bar_run.hpp), compiled once and linked into every
// program and the tests, so a program that marches the bar does not compile the march again.
#include "bar.hpp"

namespace bar {

// --- System (bar_scene.hpp) -------------------------------------------------------------

System::System(const Config& cfg_)
    : cfg(cfg_), c(wave_speed(cfg_)), dt(time_step(cfg_)), x(cfg_.layout.on(0, cfg_.L, cfg_.n)) {
  if (cfg.viscosity > 0) viscous_pairs();
  if (is_riemann(cfg)) {  // no operator: faces between neighbours (riemann.hpp)
    const Config& C = cfg;
    upwind = std::make_unique<riemann::Acoustic>(x, cfg.rho, cfg.E, riemann::limiter_named(cfg.limiter),
                                                 [&C](double t) { return p(C, t); });
    upwind->primitive = cfg.primitive;
    norm = upwind->H;
    sigma_max = NAN;  // the first level scans σ itself, each step then tallies it (riemann.hpp)
    return;
  }
  // One operator at a time, each kept only in its fast form: at 10⁶ particles a full operator
  // is 48 MB, so the peak holds one of them, not two.
  sph::Operator D = derivative(cfg, x, Field::sigma, &norm);
  const double g_v = methods::gershgorin_bound(D.scale(1 / cfg.rho));
  A_v = fast::Operator(D);
  // (the rows that can read σ_1 lie within a window's width of it; an end row's window may
  // start past it, as when its coefficient of σ_1 vanishes)
  for (std::size_t I = 0; I < std::min(D.rows(), 2 * D.width + D.bL.size()); ++I)
    p_weight.push_back((D.first[I] == 0 ? D.c[I * D.width] : 0) + (I < D.bL.size() ? D.bL[I] : 0));
  if (!one_operator(cfg)) {  // the first freed before
    D = sph::Operator();
    D = derivative(cfg, x, Field::v);
  }
  D.scale(one_operator(cfg) ? cfg.rho * cfg.E : cfg.E);                          // D_v·E
  const double g_sigma = methods::gershgorin_bound(D);
  A_sigma = fast::Operator(D);
  omega_bound = std::sqrt(g_v * g_sigma);  // ρ(M)² = ρ(M²) ≤ ‖A_v A_σ‖∞ for M = [[0, A_v], [A_σ, 0]]
}

void System::viscous_pairs() {
  const sph::Particles P(x, cfg.h_ratio * spacing(cfg), cfg.kernel);
  const double nu = cfg.viscosity * P.h * c / 6;
  cells = P.dx;
  for (std::size_t I = 0; I < x.size(); ++I)
    for (std::size_t J = I + 1; J < P.neighbours(I).second; ++J)
      viscous.push_back({I, J, nu * 2 * std::abs(P.dw_dx(I, J)) / (x[J] - x[I])});
}

void System::viscous_kick(double a, Vec& v) const {
  thread_local Vec dv;
  dv.assign(v.size(), 0);
  for (const ViscousPair& q : viscous) {
    const double dvel = v[q.J] - v[q.I];
    if (dvel >= 0) continue;  // x_J > x_I: approaching when v_J < v_I
    dv[q.I] += q.k * cells[q.J] * dvel;
    dv[q.J] -= q.k * cells[q.I] * dvel;
  }
  for (std::size_t I = 0; I < v.size(); ++I) v[I] += a * dv[I];
}

sph::TwoFields System::fields() const {
  sph::TwoFields S;
  S.kick = [this](double t, const Vec& sigma, double a, Vec& v) {
    if (!viscous.empty()) viscous_kick(a, v);
    A_v.apply_add(sigma, v, a, p(cfg, t), 0);
  };
  S.drift = [this](double, const Vec& v, double a, Vec& sigma) { sigma_max = A_sigma.apply_add_max(v, sigma, a, 0, 0); };
  S.fix_p = [](double, Vec& v) { v.back() = 0; };                     // fixed at x = L
  S.fix_q = [this](double t, Vec& sigma) { sigma[0] = p(cfg, t); };  // σ(0, t) = p(t)
  return S;
}

// --- run (bar_run.hpp) ------------------------------------------------------------------

Result run(const System& S, std::size_t steps, const std::function<void(std::size_t)>& on_level) {
  const Config& cfg = S.cfg;  // 1. The state at rest (σ_1 = p(0): the pulse starts at t = 0).
  const std::size_t N = cfg.n;
  Vec v(N, 0), sigma(N, 0);
  if (!is_riemann(cfg)) sigma[0] = p(cfg, 0);  // riemann: p enters through the face at x = 0
  Result R;
  R.x = S.upwind ? S.upwind->centre : S.x;  // riemann's values are its cells' averages (riemann.hpp)
  R.dt = S.dt;
  // 2. The probe: linear interpolation between the values i and i + 1 around it.
  const std::size_t i = std::min(std::size_t(std::upper_bound(R.x.begin(), R.x.end(), cfg.probe) - R.x.begin()), N - 1) - 1;
  const double theta = (cfg.probe - R.x[i]) / (R.x[i + 1] - R.x[i]);
  const Modal modal(cfg, cfg.probe, cfg.modes);
  std::vector<std::size_t> snap_steps;
  for (double ts : cfg.snapshots) snap_steps.push_back(std::min(steps, std::size_t(std::llround(std::max(0.0, ts) / S.dt))));
  double err = 0, err_modal = 0, norm = 0, energy_after_pulse = 0;
  const double limit = cfg.blowup * std::abs(cfg.p0);
  const bool staggered = cfg.integrator == sph::Integrator::leapfrog && !is_riemann(cfg);
  std::vector<Snapshot> pending;  // leapfrog: v^n is the mean of v^{n−1/2} and v^{n+1/2}
  // The energy ledger. Leapfrog (staggered: at level n ≥ 1 v is v^{n−½}) changes the modified
  // energy E^n = ρ/2 Σ H v^{n−½} v^{n+½} + Σ H (σ^n)²/(2E) by exactly the work of the datum,
  //   E^{n+1} − E^n = Δt ρ/2 (p^n + p^{n+1}) Σ_I H_I w_I v_I^{n+½} + H_1 ((p^{n+1})² − (p^n)²)/(2E),
  // w_I how p enters row I of the kick (its coefficient of σ_1 = p, plus the mirrors' datum
  // weight), for any scheme whose rows are skew in H away from the data, ρ H A_v = −(H A_σ)ᵀ/E
  // on the columns σ_2 … σ_N and the rows v_1 … v_{N−1} (summation by parts: sbp, sbp2 on any
  // layout, the mirrors on a uniform one; σ_1's own row, replaced by p, cancels out of the sum).
  // What the ledger calls dissipated is that work minus the change: zero to round-off for those
  // schemes, > 0 for viscosity. For a scheme not skew in H (the paper's ends, cspm or fd off the
  // lattice) the number is only the energy's departure from the work, of either sign: H is not
  // what such a scheme keeps. A growth shows anyway, as an energy far beyond the work: every
  // 32nd level (every level with viscosity or riemann) the run stops once the energy exceeds
  // twice the energy at the start plus the work done so far (the guard of the square pulse
  // with the paper's ends, which peaks at 8 GPa by 78 µs, below the 10 GPa amplitude test).
  // riemann: E = ½ Σ H (ρv² + σ²/E), its change over each step as the step summed it from the
  // faces (riemann.hpp; directly at the first and the last level, and after a viscous kick), and
  // the work its own quadrature of p's power.
  const bool ledger_lf = staggered, ledger_rk = is_riemann(cfg);
  double rk_change = 0;  // riemann: the energy change of the step just taken
  const bool per_step = ledger_rk || (ledger_lf && !S.viscous.empty());  // the least step's too
  R.ledger = ledger_lf || ledger_rk;
  double energy_prev = 0, step_work = 0;
  Vec w;  // leapfrog: v^{n+½} from v^{n−½}
  const double* H = S.norm.data();
  const auto energy_leapfrog = [&](const Vec& v_half, const Vec& sig, double t) {
    w = v_half;
    if (!S.viscous.empty()) S.viscous_kick(S.dt, w);
    S.A_v.apply_add(sig, w, S.dt, p(cfg, t), 0);
    w.back() = 0;
    double e = 0;
    for (std::size_t I = 0; I < N; ++I) e += H[I] * (0.5 * cfg.rho * v_half[I] * w[I] + sig[I] * sig[I] / (2 * cfg.E));
    return e;
  };
  const auto energy_plain = [&](const Vec& v_, const Vec& sig) {
    double e = 0;
    for (std::size_t I = 0; I < N; ++I) e += H[I] * (0.5 * cfg.rho * v_[I] * v_[I] + sig[I] * sig[I] / (2 * cfg.E));
    return e;
  };
  const auto work_leapfrog = [&](const Vec& v_half, double t0, double t1) {  // the step t0 → t1
    const double p0 = p(cfg, t0), p1 = p(cfg, t1);
    double response = 0;
    for (std::size_t I = 0; I < S.p_weight.size(); ++I) response += H[I] * S.p_weight[I] * v_half[I];
    return S.dt * cfg.rho / 2 * (p0 + p1) * response + H[0] * (p1 * p1 - p0 * p0) / (2 * cfg.E);
  };
  // 3. March; at each level n = 0..steps check for growth, record the probe and the snapshots.
  const auto stop = [&](std::size_t n, double t, bool by_energy) {  // the run stops at level n
    R.blew_up = true;
    R.energy_grew = by_energy;
    R.blowup_step = n;
    R.blowup_time = t;
    return false;
  };
  // between: a level between the steps of one riemann sweep, whose σ at the probe's two particles
  // comes from the sweep (v_, sigma_ are then the state at the sweep's end, and no branch that
  // reads them runs; max |σ| is the step's tally, σ_1 included).
  const auto level = [&](std::size_t n, double t, const Vec& v_, const Vec& sigma_, const double* between = nullptr) {
    const double s_i = between ? between[0] : sigma_[i], s_i1 = between ? between[1] : sigma_[i + 1];
    for (Snapshot& s : pending) {  // leapfrog's v^n, now that v^{n+1/2} is here
      for (std::size_t I = 0; I < N; ++I) s.v[I] = (s.v[I] + v_[I]) / 2;
      R.snapshots.push_back(std::move(s));
    }
    pending.clear();
    // max |σ|: the drift that made this level found it while writing σ (no pass of its own), bar σ_1 = p(t)
    double largest = between ? S.sigma_max : std::max(S.sigma_max, std::abs(sigma_[0]));
    if (!between && (n == 0 || S.sigma_max != S.sigma_max)) largest = fast::max_abs(sigma_);
    bool grown = !(largest <= limit);  // nan: grown
    // Forward Euler multiplies each mode's energy by 1 + (ωΔt)² a step: at a small Δt it can stay
    // under the amplitude test for the whole run. The energy ½ Σ H (ρv² + σ²/E) (H: the cells) is
    // constant once the pulse is over, so growth past 1.5 times its value then stops the run too.
    if (!grown && cfg.integrator == sph::Integrator::euler && !S.upwind && t >= cfg.t_pulse) {  // (not riemann's steps)
      double energy = 0;
      for (std::size_t I = 0; I < N; ++I)
        energy += (S.x[std::min(I + 1, N - 1)] - S.x[I == 0 ? 0 : I - 1]) * (cfg.rho * v_[I] * v_[I] + sigma_[I] * sigma_[I] / cfg.E);
      if (energy_after_pulse == 0) energy_after_pulse = energy;
      grown = energy > 1.5 * energy_after_pulse;
    }
    if (grown) return stop(n, t, false);
    if (R.ledger) {  // the energy ledger (above)
      double energy = NAN, W = 0;
      if (ledger_rk) {
        energy = n == 0 || n == steps || !S.viscous.empty() ? energy_plain(v_, sigma_) : energy_prev + rk_change;
        W = step_work;
        step_work = 0;
      } else if (n == 0) {  // E⁰: v^{±½} = ±(Δt/2) g, g = A_v σ⁰ + bL p⁰ (v⁰ = 0)
        Vec& g = w;  // (w's memory, needed later anyway: a fresh array is a first touch at 10⁶)
        g.assign(N, 0);
        S.A_v.apply_add(sigma_, g, 1, p(cfg, t), 0);
        g.back() = 0;
        energy = 0;
        for (std::size_t I = 0; I < N; ++I) energy += H[I] * (-0.5 * cfg.rho * S.dt * S.dt / 4 * g[I] * g[I] + sigma_[I] * sigma_[I] / (2 * cfg.E));
      } else {
        W = work_leapfrog(v_, t - S.dt, t);
        if (per_step || n == steps || n % 32 == 0) energy = energy_leapfrog(v_, sigma_, t);
      }
      if (n == 0) R.energy_start = energy_prev = energy;
      R.work += W;
      if (n > 0 && energy == energy) {
        if (per_step) R.least_step = std::min(R.least_step, W - (energy - energy_prev));
        energy_prev = energy;
        if (energy > 2 * (std::abs(R.energy_start) + std::max(R.work, 0.0)))
          return stop(n, t, true);
      }
      if (n == steps) {
        R.energy_end = energy;
        R.dissipated = R.work - (R.energy_end - R.energy_start);
      }
    }
    R.max_bar = std::max(R.max_bar, largest);
    const double s = (1 - theta) * s_i + theta * s_i1, s_exact = sigma_images(cfg, cfg.probe, t);
    R.t.push_back(t);
    R.sigma.push_back(s);
    R.sigma_exact.push_back(s_exact);
    R.max_probe = std::max(R.max_probe, std::abs(s));
    err += std::abs(s - s_exact);
    norm += std::abs(s_exact);
    if (cfg.modes > 0) {
      R.sigma_modal.push_back(modal(t));
      err_modal += std::abs(R.sigma_modal.back() - s_exact);
    }
    for (std::size_t k = 0; k < snap_steps.size(); ++k)
      if (snap_steps[k] == n) (staggered && n > 0 ? pending : R.snapshots).push_back({t, sigma_, v_});
    R.steps = n;
    if (on_level) on_level(n);
    return true;
  };
  if (S.upwind) {  // riemann: its own one-pass steps, each level after its step
    // Up to four steps a sweep (riemann.hpp, steps: the same bits, the state read once) wherever
    // the levels between them read only σ at the probe's two particles, which the sweep watches,
    // and the tallies: no viscous kick between the steps, no snapshot at those levels, not the last.
    using riemann::Acoustic;
    Acoustic::Watch between{2, {i, i + 1}};
    const auto took = [&](const Acoustic::Tally& t, double work) {  // what the next level reads of a step
      S.sigma_max = t.sigma_max;
      rk_change = t.energy_change;
      step_work += work;
    };
    bool going = true;
    for (std::size_t n = 0; going && level(n, double(n) * S.dt, v, sigma) && n < steps; ++n) {
      std::size_t K = 1;
      while (S.viscous.empty() && K < Acoustic::most_steps && n + K < steps &&
             std::find(snap_steps.begin(), snap_steps.end(), n + K) == snap_steps.end())
        ++K;
      double start[Acoustic::most_steps], work[Acoustic::most_steps] = {};
      for (std::size_t k = 0; k < K; ++k) start[k] = double(n + k) * S.dt;
      Acoustic::Tally T[Acoustic::most_steps];
      S.upwind->steps(start, S.dt, K, v, sigma, work, T, between);
      if (!S.viscous.empty()) S.viscous_kick(S.dt, v);  // (K = 1)
      for (std::size_t k = 0; going && k + 1 < K; ++k) {
        took(T[k], work[k]);
        ++n;
        going = level(n, double(n) * S.dt, v, sigma, between.sigma[k]);
      }
      took(T[K - 1], work[K - 1]);
    }
  } else {
    sph::march(cfg.integrator, S.fields(), 0, S.dt, steps, v, sigma, level);
  }
  if (!R.blew_up)
    for (Snapshot& s : pending) {  // the last level: v is complete
      s.v = v;
      R.snapshots.push_back(std::move(s));
    }
  R.l1 = norm > 0 ? err / norm : 0;
  R.l1_modal = norm > 0 ? err_modal / norm : 0;
  return R;
}

}  // namespace bar
