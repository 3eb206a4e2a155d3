// Hybrid integration of a rotational::Model (see include/phm/dynamics/rotational.hpp):
// Dormand–Prince 5(4) with dense output between events; the guards of all friction elements are
// checked after every step and the earliest crossing is located by TOMS 748 on the dense output;
// input kinks are hit exactly; after every restart the locked elements are re-checked together.
#include "detail/rotational_assembly.hpp"

#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <bit>
#include <limits>
#include <map>
#include <optional>

namespace phm::dynamics::rotational {

namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
constexpr double inf = std::numeric_limits<double>::infinity();

/// Everything known at one instant for one configuration.
struct Eval {
  Eigen::VectorXd f, b, y;         // generalized forces, KKT right-hand side, solution [ω̇; λ]
  std::vector<double> force_tau;   // per force element
  std::vector<double> friction_tau, friction_wrel;
  std::vector<double> lossy_tau, lossy_loss, lossy_wa;  // per LossyGear: flange_a.tau, tau_loss, w_a
  double active_power = 0, passive_power = 0;
};

/// The model's right-hand side for a given configuration of the friction elements.
class Engine {
 public:
  Engine(const detail::Assembly& a, bool energy) : a_(a), energy_(energy) {
    ev_.f.resize(static_cast<Index>(a.n));
    ev_.force_tau.resize(a.forces.size());
    ev_.friction_tau.resize(a.frictions.size());
    ev_.friction_wrel.resize(a.frictions.size());
    ev_.lossy_tau.resize(a.lossy.size());
    ev_.lossy_loss.resize(a.lossy.size());
    ev_.lossy_wa.resize(a.lossy.size());
    modes_.assign(a.frictions.size(), FrictionMode::stuck);
    codes_.assign(a.lossy.size(), detail::LossyCode::stuck);
  }
  [[nodiscard]] const detail::Assembly& assembly() const noexcept { return a_; }
  [[nodiscard]] std::size_t n() const noexcept { return a_.n; }
  [[nodiscard]] std::size_t size() const noexcept { return 2 * a_.n + a_.z_count + (energy_ ? 2 : 0); }
  [[nodiscard]] FrictionMode mode(std::size_t i) const noexcept { return modes_[i]; }
  [[nodiscard]] std::uint64_t locked() const noexcept { return locked_; }
  [[nodiscard]] detail::LossyCode code(std::size_t j) const noexcept { return codes_[j]; }
  /// Set a LossyGear's configuration; false if the new configuration is singular.
  bool set_code(std::size_t j, detail::LossyCode c) {
    codes_[j] = c;
    packed_ = 0;
    for (std::size_t k = 0; k < codes_.size(); ++k) packed_ |= static_cast<std::uint64_t>(codes_[k]) << (3 * k);
    return refresh();
  }
  /// Number of guards: one per friction element, two per LossyGear (speed, driving side).
  [[nodiscard]] std::size_t guards() const noexcept { return a_.frictions.size() + 2 * a_.lossy.size(); }
  /// Set a friction element's mode; false if the new configuration is singular.
  bool set_mode(std::size_t i, FrictionMode m) {
    modes_[i] = m;
    locked_ = m == FrictionMode::stuck ? (locked_ | (std::uint64_t{1} << i)) : (locked_ & ~(std::uint64_t{1} << i));
    return refresh();
  }
  /// Fetch (or compute and cache) the KKT inverse of the current configuration.
  bool refresh() {
    auto it = cache_.find({locked_, packed_});
    if (it == cache_.end()) {
      auto inverse = a_.kkt_inverse(locked_, packed_);
      if (!inverse) return false;
      it = cache_.emplace(std::pair{locked_, packed_}, std::move(*inverse)).first;
    }
    kinv_ = &it->second;
    return true;
  }
  [[nodiscard]] double node_w(int node, const State& x) const {
    return node >= 0 ? x[a_.n + static_cast<std::size_t>(node)] : 0.0;
  }
  [[nodiscard]] double w_rel(std::size_t i, const State& x) const {
    const auto& r = a_.frictions[i];
    return (r.p >= 0 ? x[a_.n + static_cast<std::size_t>(r.p)] : 0.0) - (r.q >= 0 ? x[a_.n + static_cast<std::size_t>(r.q)] : 0.0);
  }
  /// Row (in λ) of locked friction i.
  [[nodiscard]] Index lambda_row(std::size_t i) const {
    const std::uint64_t below = locked_ & ((std::uint64_t{1} << i) - 1);
    return static_cast<Index>(a_.kinematic.size()) + std::popcount(below);
  }
  /// Row (in λ) of the lock row of stuck LossyGear j.
  [[nodiscard]] Index lossy_lock_row(std::size_t j) const {
    Index below = 0;
    for (std::size_t k = 0; k < j; ++k) below += codes_[k] == detail::LossyCode::stuck ? 1 : 0;
    return static_cast<Index>(a_.kinematic.size()) + std::popcount(locked_) + below;
  }
  const Eval& evaluate(double t, const State& x);
  void rhs(const State& x, State& dx, double t);
  /// Guard of friction i: an event when it goes from >= 0 to < 0.
  [[nodiscard]] double guard(std::size_t i, double t, const State& x);
  /// Make ω consistent with the locked rows (smallest change in the kinetic metric).
  void project(State& x, double t) const;
  [[nodiscard]] static bool is_forward(detail::LossyCode c) noexcept {
    return c == detail::LossyCode::forward_a || c == detail::LossyCode::forward_b;
  }
  [[nodiscard]] static bool a_drives(detail::LossyCode c) noexcept {
    return c == detail::LossyCode::forward_a || c == detail::LossyCode::backward_a;
  }
  mutable std::size_t calls = 0;

 private:
  void forces(double t, const State& x, const State* z_dot_target);
  double lossy_guard(std::size_t g, double t, const State& x);
  const detail::Assembly& a_;
  bool energy_;
  std::vector<FrictionMode> modes_;
  std::vector<detail::LossyCode> codes_;
  std::uint64_t locked_ = 0, packed_ = 0;
  const Eigen::MatrixXd* kinv_ = nullptr;
  std::map<std::pair<std::uint64_t, std::uint64_t>, Eigen::MatrixXd> cache_;  // per configuration
  Eval ev_;
  State dz_;
};

void Engine::forces(double t, const State& x, const State* /*unused*/) {
  const std::size_t n = a_.n;
  ev_.f.setZero();
  ev_.active_power = ev_.passive_power = 0;
  dz_.assign(a_.z_count, 0.0);
  for (std::size_t e = 0; e < a_.forces.size(); ++e) {
    const detail::ForceRef& r = a_.forces[e];
    std::array<double, 3> phi{}, w{}, tq{};
    for (std::size_t p = 0; p < r.ports; ++p) {
      phi[p] = r.free[p] >= 0 ? x[static_cast<std::size_t>(r.free[p])] : r.ground[p];
      w[p] = r.free[p] >= 0 ? x[n + static_cast<std::size_t>(r.free[p])] : 0.0;
    }
    ForceContext c{t, std::span<const double>(phi.data(), r.ports), std::span<const double>(w.data(), r.ports),
                   std::span<const double>(x.data() + 2 * n + r.z_offset, r.z_count), std::span<double>(tq.data(), r.ports),
                   std::span<double>(dz_.data() + r.z_offset, r.z_count)};
    ev_.force_tau[e] = r.element->evaluate(c);
    double power = 0;
    for (std::size_t p = 0; p < r.ports; ++p) {
      if (r.free[p] >= 0) ev_.f[r.free[p]] += tq[p];
      power += tq[p] * w[p];
    }
    (r.element->passive() ? ev_.passive_power : ev_.active_power) += power;
  }
  for (std::size_t i = 0; i < a_.frictions.size(); ++i) {
    const auto& r = a_.frictions[i];
    const double wr = w_rel(i, x);
    ev_.friction_wrel[i] = wr;
    if (modes_[i] == FrictionMode::stuck) continue;
    const double tau = modes_[i] == FrictionMode::forward ? r.friction->sliding(wr, t) : -r.friction->sliding(-wr, t);
    ev_.friction_tau[i] = tau;
    if (r.p >= 0) ev_.f[r.p] -= tau;
    if (r.q >= 0) ev_.f[r.q] += tau;
    ev_.passive_power -= tau * wr;
  }
  // A rolling LossyGear's law τ_a − tau_loss = k·τ_a − c: the constant c puts −ratio·c on
  // flange_b's shaft and +ratio·c on the support's (rotational_components.hpp).
  for (std::size_t j = 0; j < a_.lossy.size(); ++j) {
    const auto& g = a_.lossy[j];
    const detail::LossyCode c = codes_[j];
    if (c == detail::LossyCode::stuck || g.gear->ideal()) continue;
    const double bearing = g.gear->law(is_forward(c), a_drives(c)).second * g.gear->ratio;
    if (g.b >= 0) ev_.f[g.b] -= bearing;
    if (g.s >= 0) ev_.f[g.s] += bearing;
  }
}

const Eval& Engine::evaluate(double t, const State& x) {
  ++calls;
  forces(t, x, nullptr);
  const auto nn = static_cast<Index>(a_.n);
  const Index m = kinv_->rows() - nn;
  ev_.b.resize(nn + m);
  ev_.b.head(nn) = ev_.f;
  ev_.b.tail(m).setZero();
  for (std::size_t k = 0; k < a_.kinematic.size(); ++k)
    if (a_.kinematic[k].motion != nullptr) ev_.b[nn + static_cast<Index>(k)] = a_.kinematic[k].motion->a(t);
  ev_.y.noalias() = *kinv_ * ev_.b;
  for (std::size_t k = 0; k < a_.kinematic.size(); ++k)
    if (a_.kinematic[k].motion != nullptr)
      ev_.active_power -= ev_.y[nn + static_cast<Index>(k)] * a_.kinematic[k].motion->w(t);
  for (std::size_t i = 0; i < a_.frictions.size(); ++i)
    if (modes_[i] == FrictionMode::stuck) ev_.friction_tau[i] = ev_.y[nn + lambda_row(i)];
  for (std::size_t j = 0; j < a_.lossy.size(); ++j) {
    const auto& g = a_.lossy[j];
    const double lambda = ev_.y[nn + static_cast<Index>(g.row)];
    const double wa = node_w(g.a, x) - node_w(g.s, x);
    double tau_a = lambda, loss = 0;
    if (codes_[j] == detail::LossyCode::stuck) {
      loss = ev_.y[nn + lossy_lock_row(j)];  // the lock row's multiplier is tau_loss
      tau_a += loss;
    } else if (!g.gear->ideal()) {
      const auto [k, c] = g.gear->law(is_forward(codes_[j]), a_drives(codes_[j]));
      loss = lambda - (k * lambda - c);
    }
    ev_.lossy_tau[j] = tau_a;
    ev_.lossy_loss[j] = loss;
    ev_.lossy_wa[j] = wa;
    ev_.passive_power -= loss * wa;  // the gear dissipates tau_loss·w_a
  }
  return ev_;
}

void Engine::rhs(const State& x, State& dx, double t) {
  const Eval& e = evaluate(t, x);
  const std::size_t n = a_.n;
  for (std::size_t i = 0; i < n; ++i) {
    dx[i] = x[n + i];
    dx[n + i] = e.y[static_cast<Index>(i)];
  }
  std::copy(dz_.begin(), dz_.end(), dx.begin() + static_cast<std::ptrdiff_t>(2 * n));
  if (energy_) {
    dx[2 * n + a_.z_count] = e.active_power;
    dx[2 * n + a_.z_count + 1] = -e.passive_power;
  }
}

double Engine::guard(std::size_t i, double t, const State& x) {
  if (i >= a_.frictions.size()) return lossy_guard(i - a_.frictions.size(), t, x);
  if (modes_[i] == FrictionMode::forward) return w_rel(i, x);
  if (modes_[i] == FrictionMode::backward) return -w_rel(i, x);
  const Eval& e = evaluate(t, x);
  const double lambda = e.friction_tau[i];
  const double limit = a_.frictions[i].friction->breakaway(t);
  if (a_.frictions[i].friction->kind == Friction::Kind::one_way_clutch) return limit - lambda;
  return limit - std::abs(lambda);
}

double Engine::lossy_guard(std::size_t g, double t, const State& x) {
  const std::size_t j = g % a_.lossy.size();
  const bool side = g >= a_.lossy.size();
  const detail::LossyCode c = codes_[j];
  const LossyGear& gear = *a_.lossy[j].gear;
  if (gear.ideal()) return 1.0;  // MSL: an ideal LossyGear is never stuck
  if (!side && c != detail::LossyCode::stuck) {
    const double wa = node_w(a_.lossy[j].a, x) - node_w(a_.lossy[j].s, x);
    return is_forward(c) ? wa : -wa;
  }
  if (side && c == detail::LossyCode::stuck) return 1.0;
  const Eval& e = evaluate(t, x);
  const double tau_a = e.lossy_tau[j];
  if (!side) return std::min(gear.loss_max(tau_a) - e.lossy_loss[j], e.lossy_loss[j] - gear.loss_min(tau_a));
  // Driving side (MSL tau_eta): forward τ_a − τ_bf_a >= 0 and backward τ_a + τ_bf_a < 0 mean a drives.
  const double tau_eta = is_forward(c) ? tau_a - gear.tau_bf_a() : tau_a + gear.tau_bf_a();
  const double a_side = is_forward(c) ? tau_eta : -tau_eta;
  return a_drives(c) ? a_side : -a_side;
}

void Engine::project(State& x, double t) const {
  const auto nn = static_cast<Index>(a_.n);
  const Index m = kinv_->rows() - nn;
  Eigen::VectorXd residual = Eigen::VectorXd::Zero(m);
  auto w = [&](int node) { return node >= 0 ? x[a_.n + static_cast<std::size_t>(node)] : 0.0; };
  for (std::size_t k = 0; k < a_.kinematic.size(); ++k) {
    double r = a_.kinematic[k].motion != nullptr ? -a_.kinematic[k].motion->w(t) : 0.0;
    for (const auto& [node, coef] : a_.kinematic[k].row.coef) r += coef * w(node);
    residual[static_cast<Index>(k)] = r;
  }
  for (std::size_t i = 0; i < a_.frictions.size(); ++i)
    if (modes_[i] == FrictionMode::stuck) residual[lambda_row(i)] = w_rel(i, x);
  for (std::size_t j = 0; j < a_.lossy.size(); ++j)
    if (codes_[j] == detail::LossyCode::stuck) residual[lossy_lock_row(j)] = node_w(a_.lossy[j].a, x) - node_w(a_.lossy[j].s, x);
  // [M Gᵀ; G 0][Δω; µ] = [0; −residual]: the M-orthogonal correction onto G ω = target.
  const Eigen::VectorXd dw = kinv_->topRightCorner(nn, m) * (-residual);
  for (Index k = 0; k < nn; ++k) x[a_.n + static_cast<std::size_t>(k)] += dw[k];
}

struct System {
  Engine* engine;
  void operator()(const State& x, State& dx, double t) const { engine->rhs(x, dx, t); }
};


/// Output columns of the Result (see rotational.hpp) and how to fill them.
struct Columns {
  enum class What { phi, w, a, w_rel, force_tau, friction_tau, friction_mode, kinematic_tau, lossy_tau, lossy_loss, lossy_mode };
  struct Column {
    What what;
    std::size_t index;  // node / element / friction / kinematic row
  };
  std::vector<Column> columns;
  std::vector<std::string> names;
  void add(std::string name, What what, std::size_t index) {
    names.push_back(std::move(name));
    columns.push_back({what, index});
  }
};

Columns make_columns(const detail::Assembly& a) {
  Columns c;
  std::vector<int> force_of(a.names.size(), -1), friction_of(a.names.size(), -1), kin_of(a.names.size(), -1);
  for (std::size_t e = 0; e < a.forces.size(); ++e) force_of[a.forces[e].component] = static_cast<int>(e);
  for (std::size_t i = 0; i < a.frictions.size(); ++i) friction_of[a.frictions[i].component] = static_cast<int>(i);
  for (std::size_t k = 0; k < a.kinematic.size(); ++k) kin_of[a.kinematic[k].component] = static_cast<int>(k);
  for (std::size_t comp = 0; comp < a.names.size(); ++comp) {
    const std::string& nm = a.names[comp];
    if (a.has_motion_output[comp]) {
      // Angle, speed, acceleration of the node (a Fixed-held node: constant angle, zero motion).
      const auto node = static_cast<std::size_t>(a.output_node[comp] < 0 ? a.n : static_cast<std::size_t>(a.output_node[comp]));
      c.add(nm + ".phi", Columns::What::phi, node);
      c.add(nm + ".w", Columns::What::w, node);
      c.add(nm + ".a", Columns::What::a, node);
    }
    if (force_of[comp] >= 0) c.add(nm + ".tau", Columns::What::force_tau, static_cast<std::size_t>(force_of[comp]));
    if (friction_of[comp] >= 0) {
      const auto i = static_cast<std::size_t>(friction_of[comp]);
      c.add(nm + ".w_rel", Columns::What::w_rel, i);
      c.add(nm + ".tau", Columns::What::friction_tau, i);
      c.add(nm + ".mode", Columns::What::friction_mode, i);
    }
    if (kin_of[comp] >= 0) {
      const int lossy = a.kinematic[static_cast<std::size_t>(kin_of[comp])].lossy;
      if (lossy < 0) {
        c.add(nm + ".tau", Columns::What::kinematic_tau, static_cast<std::size_t>(kin_of[comp]));
      } else {  // MSL LossyGear: flange_a.tau, tauLoss, mode
        c.add(nm + ".tau", Columns::What::lossy_tau, static_cast<std::size_t>(lossy));
        c.add(nm + ".tau_loss", Columns::What::lossy_loss, static_cast<std::size_t>(lossy));
        c.add(nm + ".mode", Columns::What::lossy_mode, static_cast<std::size_t>(lossy));
      }
    }
  }
  return c;
}

/// One hybrid simulation run.
class Run {
 public:
  Run(const detail::Assembly& a, const Options& o)
      : engine_(a, o.track_energy), o_(o), columns_(make_columns(a)),
        stepper_(odeint::make_dense_output(o.abs_tol, o.rel_tol, o.max_step, odeint::runge_kutta_dopri5<State>())) {
    n_samples_ = static_cast<Index>(std::llround(o.duration * o.sample_rate)) + 1;
    const std::size_t extra = o.track_energy ? 5 : 0;
    result_.values.resize(n_samples_, static_cast<Index>(columns_.names.size() + extra));
    result_.t.resize(n_samples_);
    result_.names = columns_.names;
    if (o.track_energy)
      for (const char* e : {"energy.kinetic", "energy.stored", "energy.work", "energy.dissipated", "energy.residual"})
        result_.names.emplace_back(e);
  }
  Result run();

 private:
  void initial_state();
  bool settle(double t);
  bool settle_lossy(std::size_t j, double t);
  bool not_chattering(double t);
  bool configured(bool regular, bool locked, double t);
  static detail::LossyCode flip_side(detail::LossyCode c);
  bool switch_lossy(std::size_t j, detail::LossyCode to, double t);
  [[nodiscard]] bool lossy_stuck_guard(std::size_t i) const;
  bool lossy_event(std::size_t g, FrictionMode direction, double t);
  void emit(double tk, const State& x);
  [[nodiscard]] double next_kink(double after) const;
  std::optional<std::pair<std::size_t, double>> locate(double t0, double t1, FrictionMode& direction);
  bool switch_mode(std::size_t i, FrictionMode to, double t);
  void restart(double t, double dt);
  bool advance();
  void finish();
  [[nodiscard]] double grid(Index k) const { return static_cast<double>(k) / o_.sample_rate; }
  [[nodiscard]] double stored(double t, const State& x) const;

  Engine engine_;
  Options o_;
  Columns columns_;
  Result result_;
  odeint::result_of::make_dense_output<odeint::runge_kutta_dopri5<State>>::type stepper_;
  State x_, scratch_;
  Index k_ = 0, n_samples_ = 0;
  double t_ = 0, t_next_ = 0, t_end_ = 0, kinetic0_ = 0, stored0_ = 0;
  bool just_restarted_ = true;
  double last_event_time_ = -1;
  std::size_t same_time_events_ = 0;
};

double Run::stored(double t, const State& x) const {
  const auto& a = engine_.assembly();
  double u = 0;
  for (const auto& r : a.forces) {
    std::array<double, 3> phi{}, w{}, tq{};
    for (std::size_t p = 0; p < r.ports; ++p) {
      phi[p] = r.free[p] >= 0 ? x[static_cast<std::size_t>(r.free[p])] : r.ground[p];
      w[p] = r.free[p] >= 0 ? x[a.n + static_cast<std::size_t>(r.free[p])] : 0.0;
    }
    State dz(r.z_count);
    const ForceContext c{t, std::span<const double>(phi.data(), r.ports), std::span<const double>(w.data(), r.ports),
                         std::span<const double>(x.data() + 2 * a.n + r.z_offset, r.z_count),
                         std::span<double>(tq.data(), r.ports), std::span<double>(dz)};
    u += r.element->stored_energy(c);
  }
  return u;
}

void Run::emit(double tk, const State& x) {
  const Eval& e = engine_.evaluate(tk, x);
  const auto& a = engine_.assembly();
  const std::size_t n = a.n;
  result_.t[k_] = tk;
  Index col = 0;
  for (const auto& c : columns_.columns) {
    double v = 0;
    switch (c.what) {
      case Columns::What::phi: v = c.index < n ? x[c.index] : 0.0; break;
      case Columns::What::w: v = c.index < n ? x[n + c.index] : 0.0; break;
      case Columns::What::a: v = c.index < n ? e.y[static_cast<Index>(c.index)] : 0.0; break;
      case Columns::What::w_rel: v = e.friction_wrel[c.index]; break;
      case Columns::What::force_tau: v = e.force_tau[c.index]; break;
      case Columns::What::friction_tau: v = e.friction_tau[c.index]; break;
      case Columns::What::friction_mode: v = static_cast<double>(static_cast<int>(engine_.mode(c.index))); break;
      case Columns::What::kinematic_tau: v = e.y[static_cast<Index>(n + c.index)]; break;
      case Columns::What::lossy_tau: v = e.lossy_tau[c.index]; break;
      case Columns::What::lossy_loss: v = e.lossy_loss[c.index]; break;
      case Columns::What::lossy_mode: {
        const detail::LossyCode code = engine_.code(c.index);
        v = code == detail::LossyCode::stuck ? 0.0 : (Engine::is_forward(code) ? 1.0 : -1.0);
        break;
      }
    }
    result_.values(k_, col++) = v;
  }
  if (o_.track_energy) {
    double kinetic = 0;
    for (std::size_t i = 0; i < n; ++i) kinetic += 0.5 * a.J[static_cast<Index>(i)] * x[n + i] * x[n + i];
    const double u = stored(tk, x);
    const double work = x[2 * n + a.z_count], absorbed = x[2 * n + a.z_count + 1];
    if (k_ == 0) {
      kinetic0_ = kinetic;
      stored0_ = u;
    }
    // Absorbed by passive elements = stored + dissipated; ΔKE = work − absorbed.
    result_.values(k_, col++) = kinetic;
    result_.values(k_, col++) = u;
    result_.values(k_, col++) = work;
    result_.values(k_, col++) = absorbed - (u - stored0_);
    result_.values(k_, col++) = kinetic - kinetic0_ - work + absorbed;
  }
  ++k_;
}

void Run::initial_state() {
  const auto& a = engine_.assembly();
  const std::size_t n = a.n;
  x_.assign(engine_.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    x_[i] = a.phi0[static_cast<Index>(i)];
    x_[n + i] = a.w0[static_cast<Index>(i)];
  }
  std::copy(a.z0.begin(), a.z0.end(), x_.begin() + static_cast<std::ptrdiff_t>(2 * n));
  scratch_ = x_;  // the dense output's calc_state does not resize its output
  for (std::size_t i = 0; i < a.frictions.size(); ++i) {
    const double wr = engine_.w_rel(i, x_);
    if (wr < 0 && a.frictions[i].friction->kind == Friction::Kind::one_way_clutch)
      phm::detail::raise<invalid_argument>(a.names[a.frictions[i].component],
                                           ": a one-way clutch needs an initial relative speed >= 0, got ", wr);
    (void)engine_.set_mode(i, wr > 0 ? FrictionMode::forward : (wr < 0 ? FrictionMode::backward : FrictionMode::stuck));
  }
  for (std::size_t j = 0; j < a.lossy.size(); ++j) {
    const double wa = engine_.node_w(a.lossy[j].a, x_) - engine_.node_w(a.lossy[j].s, x_);
    using detail::LossyCode;
    (void)engine_.set_code(j, a.lossy[j].gear->ideal() || wa > 0 ? LossyCode::forward_a
                                                                 : (wa < 0 ? LossyCode::backward_a : LossyCode::stuck));
  }
  if (!engine_.refresh())
    phm::detail::raise<invalid_argument>("phm::dynamics::rotational::simulate: the initial configuration is singular");
  just_restarted_ = true;
}

bool Run::switch_mode(std::size_t i, FrictionMode to, double t) {
  const auto& a = engine_.assembly();
  result_.events.push_back({t, a.names[a.frictions[i].component], engine_.mode(i), to});
  return not_chattering(t) && configured(engine_.set_mode(i, to), to == FrictionMode::stuck, t);
}

/// Count events at one instant; false (status chattering) after 100 of them.
bool Run::not_chattering(double t) {
  same_time_events_ = (t - last_event_time_ <= 1e-12) ? same_time_events_ + 1 : 0;
  last_event_time_ = t;
  if (same_time_events_ <= 100) return true;
  result_.status = Status::chattering;
  return false;
}

/// After a configuration change: false (status event_failure) if it is singular; a new lock
/// row projects the speeds onto it.
bool Run::configured(bool regular, bool locked, double t) {
  if (!regular) {
    result_.status = Status::event_failure;
    return false;
  }
  if (locked) engine_.project(x_, t);
  return true;
}

/// Re-check every locked element at t (together: their torques come from one linear system);
/// break loose those whose torque exceeds the breakaway torque, one at a time.
bool Run::settle(double t) {
  const auto& a = engine_.assembly();
  for (std::size_t iteration = 0; iteration <= 2 * (a.frictions.size() + 2 * a.lossy.size()) + 1; ++iteration) {
    bool changed = false;
    for (std::size_t i = 0; i < a.frictions.size() && !changed; ++i) {
      if (engine_.mode(i) != FrictionMode::stuck || !(engine_.guard(i, t, x_) < 0)) continue;
      const double lambda = engine_.evaluate(t, x_).friction_tau[i];
      const bool forward = a.frictions[i].friction->kind == Friction::Kind::one_way_clutch || lambda > 0;
      if (!switch_mode(i, forward ? FrictionMode::forward : FrictionMode::backward, t)) return false;
      changed = true;
    }
    for (std::size_t j = 0; j < a.lossy.size() && !changed; ++j) changed = settle_lossy(j, t);
    if (result_.status != Status::ok) return false;
    if (!changed) return true;
  }
  result_.status = Status::chattering;
  return false;
}

/// A stuck LossyGear whose tau_loss left [loss_min, loss_max] starts rolling; a rolling one
/// whose driving side is inconsistent flips it. True when something changed.
bool Run::settle_lossy(std::size_t j, double t) {
  using detail::LossyCode;
  const auto& a = engine_.assembly();
  const std::size_t f = a.frictions.size(), l = a.lossy.size();
  const LossyCode c = engine_.code(j);
  if (c == LossyCode::stuck) {
    if (!(engine_.guard(f + j, t, x_) < 0)) return false;
    const Eval& e = engine_.evaluate(t, x_);
    const bool forward = e.lossy_loss[j] - a.lossy[j].gear->loss_max(e.lossy_tau[j]) >
                         a.lossy[j].gear->loss_min(e.lossy_tau[j]) - e.lossy_loss[j];
    (void)switch_lossy(j, forward ? LossyCode::forward_a : LossyCode::backward_a, t);
    return true;
  }
  if (!(engine_.guard(f + l + j, t, x_) < 0)) return false;
  (void)switch_lossy(j, flip_side(c), t);
  return true;
}

detail::LossyCode Run::flip_side(detail::LossyCode c) {
  using detail::LossyCode;
  switch (c) {
    case LossyCode::forward_a: return LossyCode::forward_b;
    case LossyCode::forward_b: return LossyCode::forward_a;
    case LossyCode::backward_a: return LossyCode::backward_b;
    case LossyCode::backward_b: return LossyCode::backward_a;
    default: return c;
  }
}

/// True when guard i (>= the friction count) is the breakaway guard of a stuck LossyGear.
bool Run::lossy_stuck_guard(std::size_t i) const {
  const std::size_t g = i - engine_.assembly().frictions.size(), l = engine_.assembly().lossy.size();
  return g < l && engine_.code(g) == detail::LossyCode::stuck;
}

/// Handle LossyGear guard g (speed guards first, then side guards): roll → stuck, stuck →
/// roll in `direction`, or flip the driving side.
bool Run::lossy_event(std::size_t g, FrictionMode direction, double t) {
  using detail::LossyCode;
  const std::size_t l = engine_.assembly().lossy.size(), j = g % l;
  const LossyCode c = engine_.code(j);
  if (g >= l) return switch_lossy(j, flip_side(c), t);
  if (c != LossyCode::stuck) return switch_lossy(j, LossyCode::stuck, t);
  return switch_lossy(j, direction == FrictionMode::forward ? LossyCode::forward_a : LossyCode::backward_a, t);
}

/// Switch LossyGear j (event log: stuck / forward / backward, as MSL's gear.mode).
bool Run::switch_lossy(std::size_t j, detail::LossyCode to, double t) {
  using detail::LossyCode;
  const auto& a = engine_.assembly();
  auto mode = [](LossyCode c) {
    return c == LossyCode::stuck ? FrictionMode::stuck : (Engine::is_forward(c) ? FrictionMode::forward : FrictionMode::backward);
  };
  const LossyCode from = engine_.code(j);
  if (mode(from) != mode(to)) result_.events.push_back({t, a.names[a.lossy[j].component], mode(from), mode(to)});
  return not_chattering(t) && configured(engine_.set_code(j, to), to == LossyCode::stuck, t);
}

double Run::next_kink(double after) const {
  const auto& a = engine_.assembly();
  double k = inf;
  for (const auto& r : a.forces) k = std::min(k, r.element->next_kink(after));
  for (const auto& r : a.frictions) k = std::min(k, r.friction->f_normalized.kink_after(after));
  for (const auto& r : a.kinematic)
    if (r.motion != nullptr) k = std::min({k, r.motion->w.kink_after(after), r.motion->a.kink_after(after)});
  return k;
}

/// Earliest guard crossing in [t0, t1] (TOMS 748 on the dense output), or an immediate event
/// at t0 when a guard is already <= 0 there; `direction` is the breakaway direction of a
/// locked element.
std::optional<std::pair<std::size_t, double>> Run::locate(double t0, double t1, FrictionMode& direction) {
  const auto& a = engine_.assembly();
  std::optional<std::pair<std::size_t, double>> best;
  const State& x0 = stepper_.previous_state();
  const State& x1 = stepper_.current_state();
  const std::size_t frictions = a.frictions.size();
  for (std::size_t i = 0; i < engine_.guards(); ++i) {
    const double g0 = engine_.guard(i, t0, x0), g1 = engine_.guard(i, t1, x1);
    if (!(g1 < 0)) continue;
    double te = t0;
    if (g0 > 0) {
      auto g = [&](double s) {
        stepper_.calc_state(s, scratch_);
        return engine_.guard(i, s, scratch_);
      };
      const double tol = std::max(o_.event_tol, 8 * std::numeric_limits<double>::epsilon() * std::abs(t1));
      std::uintmax_t iterations = 200;
      te = boost::math::tools::toms748_solve(g, t0, t1, g0, g1, [tol](double l, double r) { return r - l <= tol; },
                                             iterations).second;
    } else if (just_restarted_ && (i >= frictions ? !lossy_stuck_guard(i) : engine_.mode(i) != FrictionMode::stuck)) {
      continue;  // a sliding element that has just started at ω_rel = 0 (or a gear's side just chosen)
    }
    if (best && !(te < best->second)) continue;
    best = std::make_pair(i, te);
    if (i >= frictions) {
      if (!lossy_stuck_guard(i)) continue;
      if (g0 > 0) stepper_.calc_state(te, scratch_);
      const Eval& e = g0 > 0 ? engine_.evaluate(te, scratch_) : engine_.evaluate(t1, x1);
      const std::size_t j = i - frictions;
      // The bound that tau_loss has crossed (the farther outside of the two) gives the direction.
      const double over = e.lossy_loss[j] - a.lossy[j].gear->loss_max(e.lossy_tau[j]);
      const double under = a.lossy[j].gear->loss_min(e.lossy_tau[j]) - e.lossy_loss[j];
      direction = over > under ? FrictionMode::forward : FrictionMode::backward;
    } else if (engine_.mode(i) == FrictionMode::stuck) {
      if (g0 > 0) stepper_.calc_state(te, scratch_);
      const double lambda = g0 > 0 ? engine_.evaluate(te, scratch_).friction_tau[i] : engine_.evaluate(t1, x1).friction_tau[i];
      direction = a.frictions[i].friction->kind == Friction::Kind::one_way_clutch || lambda > 0 ? FrictionMode::forward
                                                                                                 : FrictionMode::backward;
    }
  }
  return best;
}

void Run::restart(double t, double dt) {
  t_ = t;
  stepper_.initialize(x_, t, std::max(std::min(dt, t_next_ - t), 1e-15));
  just_restarted_ = true;
}

/// One step: integrate, locate events, sample, switch. False when the run is over.
bool Run::advance() {
  const double tc = stepper_.current_time();
  if (tc + stepper_.current_time_step() > t_next_) {
    scratch_ = stepper_.current_state();
    stepper_.initialize(scratch_, tc, t_next_ - tc);
  }
  try {
    stepper_.do_step(System{&engine_});
  } catch (const odeint::step_adjustment_error&) {
    result_.status = Status::step_failure;
    return false;
  }
  // An input that overflows makes the error estimate NaN, which odeint's step control accepts:
  // stop at the last finite state rather than sample NaN (docs/dynamics.md §9).
  const State& reached = stepper_.current_state();
  if (!std::all_of(reached.begin(), reached.end(), [](double v) { return std::isfinite(v); })) {
    result_.status = Status::step_failure;
    return false;
  }
  if (++result_.steps > o_.max_steps) {
    result_.status = Status::step_limit;
    return false;
  }
  const double t0 = stepper_.previous_time(), t1 = stepper_.current_time();
  FrictionMode direction = FrictionMode::forward;
  std::optional<std::pair<std::size_t, double>> event;
  try {
    event = locate(t0, t1, direction);
  } catch (const std::exception&) {  // a root finder failure is a numerical outcome
    result_.status = Status::event_failure;
    return false;
  }
  const double t_stop = event ? event->second : t1;
  while (k_ < n_samples_ && (event ? grid(k_) < t_stop : grid(k_) <= t1)) {
    stepper_.calc_state(grid(k_), scratch_);
    emit(grid(k_), scratch_);
  }
  if (event) {
    stepper_.calc_state(t_stop, x_);
    const std::size_t i = event->first;
    if (i < engine_.assembly().frictions.size()) {
      const FrictionMode to = engine_.mode(i) == FrictionMode::stuck ? direction : FrictionMode::stuck;
      if (!switch_mode(i, to, t_stop)) return false;
    } else if (!lossy_event(i - engine_.assembly().frictions.size(), direction, t_stop)) {
      return false;
    }
    if (!settle(t_stop)) return false;
    if (t_next_ - t_stop <= kink_slack * std::max(1.0, std::abs(t_next_))) {  // the event sits on a kink
      if (t_next_ >= t_end_) {
        while (k_ < n_samples_) emit(grid(k_), x_);
        return false;
      }
      ++result_.time_events;
      t_next_ = std::min(next_kink(t_stop), t_end_);
    }
    restart(t_stop, o_.initial_step);
    return true;
  }
  just_restarted_ = false;
  t_ = t1;
  if (t1 >= t_next_ - kink_slack * std::max(1.0, std::abs(t_next_))) {
    if (t_next_ >= t_end_) {
      while (k_ < n_samples_) emit(grid(k_), stepper_.current_state());
      return false;
    }
    ++result_.time_events;
    x_ = stepper_.current_state();
    const double dt = std::min(stepper_.current_time_step(), o_.max_step);
    if (!settle(t_next_)) return false;  // an input jump may break locked elements loose
    const double t = t_next_;
    t_next_ = std::min(next_kink(t), t_end_);
    restart(t, dt);
  }
  return true;
}

Result Run::run() {
  initial_state();
  t_end_ = grid(n_samples_ - 1);
  t_next_ = std::min(next_kink(0.0), t_end_);
  if (!settle(0.0)) return std::move(result_);
  if (t_end_ <= 0) {
    emit(0.0, x_);
  } else {
    restart(0.0, o_.initial_step);
    while (k_ < n_samples_ && advance()) {
    }
  }
  if (k_ < n_samples_) {  // truncated run: keep what was sampled
    result_.t.conservativeResize(k_);
    result_.values.conservativeResize(k_, Eigen::NoChange);
  }
  result_.rhs_evaluations = engine_.calls;
  return std::move(result_);
}

}  // namespace

Vector Result::column(std::string_view name) const {
  for (std::size_t c = 0; c < names.size(); ++c)
    if (names[c] == name) return values.col(static_cast<Index>(c));
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  phm::detail::raise<invalid_argument>("phm::dynamics::rotational::Result: no column named '", name, "' (columns: ", all, ")");
}

Result simulate(const Model& model, const Options& options) {
  const std::string where = "phm::dynamics::rotational::simulate: options";
  PHM_CHECK(std::isfinite(options.duration) && options.duration >= 0, where, "duration must be finite and >= 0, got ", options.duration);
  PHM_CHECK(std::isfinite(options.sample_rate) && options.sample_rate > 0, where, "sample_rate must be positive, got ", options.sample_rate);
  PHM_CHECK(options.abs_tol > 0 && options.rel_tol > 0, where, "tolerances must be positive");
  PHM_CHECK(options.max_step > 0 && options.initial_step > 0 && options.event_tol > 0, where,
            "max_step, initial_step and event_tol must be positive");
  Run run(model.assembly(), options);
  return run.run();
}

}  // namespace phm::dynamics::rotational
