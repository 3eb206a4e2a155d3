// Event-driven integration of the drivetrain (see include/phm/dynamics/simulate.hpp).
// Compiled once here so that users and tests do not instantiate odeint in every file.
#include <phm/dynamics/simulate.hpp>

#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>

namespace phm::dynamics {

std::string_view to_string(Status status) noexcept {
  switch (status) {
    case Status::ok: return "ok";
    case Status::step_limit: return "step_limit";
    case Status::step_failure: return "step_failure";
    case Status::chattering: return "chattering";
    case Status::event_failure: return "event_failure";
  }
  return "unknown";
}

namespace {

namespace odeint = boost::numeric::odeint;

/// Torques and accelerations at one instant for one friction mode.
struct Forces {
  double drive = 0, spring = 0, disturbance = 0, friction = 0, holding = 0, motor_acc = 0, load_acc = 0;
};

/// The drivetrain with its parameters unpacked for the right-hand side.
class Model {
 public:
  explicit Model(const Drivetrain& p)
      : p_(p),
        jm_(p.motor_inertia),
        jl_(p.load_inertia),
        j_(p.motor_inertia + p.load_inertia),
        c_(p.stiffness),
        d_(p.damping),
        rel0_(p.spring_offset),
        rigid_(p.rigid),
        regularized_(p.friction.law == FrictionLaw::regularized),
        peak_(p.friction.peak),
        eps_(p.friction.regularization_speed),
        tau0_table_(p.friction.sliding_torque(0.0)) {}

  [[nodiscard]] bool rigid() const noexcept { return rigid_; }
  [[nodiscard]] bool regularized() const noexcept { return regularized_; }
  [[nodiscard]] double damping() const noexcept { return rigid_ ? 0.0 : d_; }
  /// Breakaway torque peak·τ0(t) [N·m].
  [[nodiscard]] double breakaway(double t) const noexcept { return peak_ * tau0_table_ * p_.friction.scale(t); }

  template <class S>
  [[nodiscard]] Forces forces(double t, const S& x, FrictionMode mode) const {
    ++rhs_calls;
    Forces f;
    const DrivetrainState st{x[0], x[1], x[2], x[3]};
    f.drive = p_.drive(t);
    f.disturbance = p_.disturbance_torque(t, st);
    if (!rigid_) f.spring = c_ * (x[0] - x[2] - rel0_) + d_ * (x[1] - x[3]);
    f.holding = rigid_ ? f.drive + f.disturbance : f.drive - f.spring;
    const double w = x[1];
    bool stuck = false;
    if (regularized_) {
      f.friction = p_.friction.scale(t) * p_.friction.sliding_torque(std::abs(w)) * std::tanh(w / eps_);
    } else if (mode == FrictionMode::forward) {
      f.friction = p_.friction.scale(t) * p_.friction.sliding_torque(w);
    } else if (mode == FrictionMode::backward) {
      f.friction = -p_.friction.scale(t) * p_.friction.sliding_torque(-w);
    } else {
      f.friction = f.holding;
      stuck = true;
    }
    if (rigid_) {
      f.motor_acc = stuck ? 0.0 : (f.holding - f.friction) / j_;
      f.load_acc = f.motor_acc;
    } else {
      f.motor_acc = stuck ? 0.0 : (f.holding - f.friction) / jm_;
      f.load_acc = (f.spring + f.disturbance) / jl_;
    }
    return f;
  }

  /// Event function of `mode`: an event when it goes from >= 0 to < 0.
  template <class S>
  [[nodiscard]] double event_function(double t, const S& x, FrictionMode mode) const {
    switch (mode) {
      case FrictionMode::forward: return x[1];
      case FrictionMode::backward: return -x[1];
      case FrictionMode::stuck: return breakaway(t) - std::abs(forces(t, x, mode).holding);
    }
    return 1.0;
  }

  /// MSL decision at zero motor speed: slide if the holding torque exceeds the breakaway torque.
  template <class S>
  [[nodiscard]] FrictionMode decide(double t, const S& x) const {
    const double sa = forces(t, x, FrictionMode::stuck).holding;
    const double limit = breakaway(t);
    if (sa > limit) return FrictionMode::forward;
    if (sa < -limit) return FrictionMode::backward;
    return FrictionMode::stuck;
  }

  mutable std::size_t rhs_calls = 0;

 private:
  const Drivetrain& p_;
  double jm_, jl_, j_, c_, d_, rel0_;
  bool rigid_, regularized_;
  double peak_, eps_, tau0_table_;
};

/// The odeint system: x = (φm, ωm, φL, ωL[, work, friction loss, damper loss]).
template <std::size_t N>
struct Rhs {
  const Model* model;
  FrictionMode mode;
  void operator()(const std::array<double, N>& x, std::array<double, N>& dxdt, double t) const {
    const Forces f = model->forces(t, x, mode);
    const bool stuck = !model->regularized() && mode == FrictionMode::stuck;
    dxdt[0] = stuck ? 0.0 : x[1];
    dxdt[1] = f.motor_acc;
    dxdt[2] = x[3];
    dxdt[3] = f.load_acc;
    if constexpr (N == 7) {
      const double dw = x[1] - x[3];
      dxdt[4] = f.drive * x[1] + f.disturbance * x[3];
      dxdt[5] = stuck ? 0.0 : f.friction * x[1];
      dxdt[6] = model->damping() * dw * dw;
    }
  }
};

/// Fixed-step Dormand–Prince 5 with its continuous extension, offering the subset of the
/// interface of odeint's dense-output stepper that run() uses (no error control).
template <class State>
class FixedStepDense {
 public:
  explicit FixedStepDense(double h) : h_(h) {}
  void initialize(const State& x, double t, double dt) {
    x_cur_ = x;
    t_cur_ = t;
    dt_ = dt;
    deriv_ready_ = false;
  }
  template <class System>
  std::pair<double, double> do_step(System system) {
    auto& sys = static_cast<typename System::type&>(system);
    if (!deriv_ready_) {
      sys(x_cur_, d_cur_, t_cur_);
      deriv_ready_ = true;
    }
    x_old_ = x_cur_;
    d_old_ = d_cur_;
    t_old_ = t_cur_;
    stepper_.do_step(sys, x_old_, d_old_, t_old_, x_cur_, d_cur_, dt_);
    t_cur_ = t_old_ + dt_;
    dt_ = h_;
    return {t_old_, t_cur_};
  }
  void calc_state(double t, State& x) const { stepper_.calc_state(t, x, x_old_, d_old_, t_old_, x_cur_, d_cur_, t_cur_); }
  [[nodiscard]] const State& current_state() const noexcept { return x_cur_; }
  [[nodiscard]] const State& previous_state() const noexcept { return x_old_; }
  [[nodiscard]] double current_time() const noexcept { return t_cur_; }
  [[nodiscard]] double previous_time() const noexcept { return t_old_; }
  [[nodiscard]] double current_time_step() const noexcept { return dt_; }

 private:
  mutable odeint::runge_kutta_dopri5<State> stepper_;
  double h_;
  State x_cur_{}, x_old_{}, d_cur_{}, d_old_{};
  double t_cur_ = 0, t_old_ = 0, dt_ = 0;
  bool deriv_ready_ = false;
};

double sign_mode(double w) noexcept { return w > 0 ? 1.0 : (w < 0 ? -1.0 : 0.0); }

/// The signals of a Trajectory that have one entry per grid time.
std::vector<Vector*> sampled_signals(Trajectory& tr, bool energy) {
  std::vector<Vector*> v{&tr.t, &tr.phi, &tr.omega, &tr.alpha, &tr.motor_phi, &tr.motor_omega, &tr.motor_alpha,
                         &tr.drive_torque, &tr.spring_torque, &tr.friction_torque, &tr.disturbance_torque,
                         &tr.friction_mode};
  if (energy) v.insert(v.end(), {&tr.work, &tr.friction_loss, &tr.damper_loss});
  return v;
}

/// One event-driven run of the drivetrain (the algorithm of docs/dynamics.md §2): a step loop
/// with state events of the friction mode located by TOMS 748 and input kinks hit exactly.
template <std::size_t N, bool Fixed>
class DrivetrainRun {
 public:
  using State = std::array<double, N>;
  DrivetrainRun(const Drivetrain& p, const SimulationOptions& o)
      : p_(p), o_(o), io_(o.integrator), model_(p), stepper_(make_stepper(o.integrator)),
        restart_step_(Fixed ? io_.fixed_step : io_.initial_step), rhs_{&model_, FrictionMode::stuck} {
    n_ = static_cast<Index>(std::llround(o.duration * o.sample_rate));
    t_end_ = static_cast<double>(n_ - 1) / o.sample_rate;
    for (Vector* v : sampled_signals(tr_, N == 7)) v->resize(n_);
  }
  Trajectory run();

 private:
  static auto make_stepper(const IntegratorOptions& io) {
    if constexpr (Fixed)
      return FixedStepDense<State>(io.fixed_step);
    else
      return odeint::make_dense_output(io.abs_tol, io.rel_tol, io.max_step, odeint::runge_kutta_dopri5<State>());
  }
  [[nodiscard]] double grid(Index k) const { return static_cast<double>(k) / o_.sample_rate; }
  void initial_state();
  void emit(const State& xs, double tk);
  bool step();
  bool locate(double t0, double t1, bool& event, double& t_stop, bool& immediate, FrictionMode& immediate_direction);
  bool switch_at_event(double t_stop, bool immediate, FrictionMode immediate_direction);
  bool pass_kink();
  void set_mode(FrictionMode m) {
    mode_ = m;
    rhs_.mode = m;
  }

  const Drivetrain& p_;
  const SimulationOptions& o_;
  const IntegratorOptions& io_;
  const Model model_;
  decltype(make_stepper(std::declval<const IntegratorOptions&>())) stepper_;
  const double restart_step_;  // first step after a restart at an event (the fixed-step mode keeps its step)
  Rhs<N> rhs_;
  Trajectory tr_;
  Index n_ = 0, k_ = 0;
  double t_end_ = 0, t_ = 0, t_next_ = 0, last_event_time_ = -1;
  State x_{}, scratch_{};
  FrictionMode mode_ = FrictionMode::stuck;
  bool just_switched_ = true;
  std::size_t events_at_same_time_ = 0;
};

template <std::size_t N, bool Fixed>
void DrivetrainRun<N, Fixed>::initial_state() {
  x_[0] = o_.initial.motor_phi;
  x_[1] = o_.initial.motor_omega;
  x_[2] = p_.rigid ? x_[0] : o_.initial.load_phi;
  x_[3] = p_.rigid ? x_[1] : o_.initial.load_omega;
  FrictionMode mode = FrictionMode::stuck;
  if (!model_.regularized()) {
    if (x_[1] > 0) mode = FrictionMode::forward;
    else if (x_[1] < 0) mode = FrictionMode::backward;
    else mode = model_.decide(0.0, x_);
  }
  set_mode(mode);
}

template <std::size_t N, bool Fixed>
void DrivetrainRun<N, Fixed>::emit(const State& xs, double tk) {
  const Forces f = model_.forces(tk, xs, mode_);
  tr_.t[k_] = tk;
  tr_.phi[k_] = xs[2];
  tr_.omega[k_] = xs[3];
  tr_.alpha[k_] = f.load_acc;
  tr_.motor_phi[k_] = xs[0];
  tr_.motor_omega[k_] = xs[1];
  tr_.motor_alpha[k_] = f.motor_acc;
  tr_.drive_torque[k_] = f.drive;
  tr_.spring_torque[k_] = f.spring;
  tr_.friction_torque[k_] = f.friction;
  tr_.disturbance_torque[k_] = f.disturbance;
  tr_.friction_mode[k_] = model_.regularized() ? sign_mode(xs[1]) : static_cast<double>(static_cast<int>(mode_));
  if constexpr (N == 7) {
    tr_.work[k_] = xs[4];
    tr_.friction_loss[k_] = xs[5];
    tr_.damper_loss[k_] = xs[6];
  }
  ++k_;
}

/// State event of the active friction mode in [t0, t1]? False when the root finder failed.
template <std::size_t N, bool Fixed>
bool DrivetrainRun<N, Fixed>::locate(double t0, double t1, bool& event, double& t_stop, bool& immediate,
                                     FrictionMode& immediate_direction) {
  const double g0 = model_.event_function(t0, stepper_.previous_state(), mode_);
  const double g1 = model_.event_function(t1, stepper_.current_state(), mode_);
  // A stuck bearing whose guard is already <= 0 at the step start (zero breakaway torque,
  // or a time factor 0 at the start) breaks loose at once: an immediate event at t0.
  immediate = g1 < 0 && !(g0 > 0) && (!just_switched_ || mode_ == FrictionMode::stuck);
  if (immediate) {
    event = true;
    t_stop = t0;
    stepper_.calc_state(t1, scratch_);  // direction of the breakaway: the sign of sa just after t0
    immediate_direction = model_.forces(t1, scratch_, mode_).holding >= 0 ? FrictionMode::forward : FrictionMode::backward;
    return true;
  }
  if (!(g1 < 0 && g0 > 0)) return true;
  auto g = [&](double s) {
    stepper_.calc_state(s, scratch_);
    return model_.event_function(s, scratch_, mode_);
  };
  const double tol = std::max(io_.event_tol, 8 * std::numeric_limits<double>::epsilon() * std::abs(t1));
  std::uintmax_t iterations = 200;
  try {
    const auto bracket = boost::math::tools::toms748_solve(
        g, t0, t1, g0, g1, [tol](double a, double b) { return b - a <= tol; }, iterations);
    t_stop = bracket.second;
  } catch (const std::exception&) {  // a numerical outcome, reported as a status
    tr_.stats.status = Status::event_failure;
    return false;
  }
  event = true;
  return true;
}

/// Apply the friction switch at t_stop and restart there. False when the run is over.
template <std::size_t N, bool Fixed>
bool DrivetrainRun<N, Fixed>::switch_at_event(double t_stop, bool immediate, FrictionMode immediate_direction) {
  IntegrationStats& st = tr_.stats;
  stepper_.calc_state(t_stop, x_);
  FrictionMode next;
  if (mode_ == FrictionMode::stuck && immediate) {
    next = immediate_direction;
  } else if (mode_ == FrictionMode::stuck) {
    next = model_.forces(t_stop, x_, mode_).holding >= 0 ? FrictionMode::forward : FrictionMode::backward;
  } else {
    x_[1] = 0;
    if (p_.rigid) x_[3] = 0;
    next = model_.decide(t_stop, x_);
  }
  tr_.events.push_back({t_stop, mode_, next});
  ++st.events;
  events_at_same_time_ = (t_stop - last_event_time_ <= 1e-12) ? events_at_same_time_ + 1 : 0;
  last_event_time_ = t_stop;
  if (events_at_same_time_ > 100) {
    st.status = Status::chattering;
    t_ = t_stop;
    return false;
  }
  set_mode(next);
  t_ = t_stop;
  just_switched_ = true;
  if (t_next_ - t_ <= kink_slack * std::max(1.0, std::abs(t_next_))) {  // the event sits on a kink
    if (t_next_ >= t_end_) {
      while (k_ < n_) emit(x_, grid(k_));
      return false;
    }
    ++st.time_events;
    t_next_ = std::min(p_.next_kink(t_), t_end_);
  }
  stepper_.initialize(x_, t_, std::min(restart_step_, t_next_ - t_));
  return true;
}

/// The step ended on an input kink: restart there (a jump may break the bearing loose).
template <std::size_t N, bool Fixed>
bool DrivetrainRun<N, Fixed>::pass_kink() {
  IntegrationStats& st = tr_.stats;
  if (t_next_ >= t_end_) {
    while (k_ < n_) emit(stepper_.current_state(), grid(k_));  // only the last grid point can remain
    t_ = t_end_;
    return false;
  }
  ++st.time_events;
  x_ = stepper_.current_state();
  t_ = t_next_;
  if (!model_.regularized() && mode_ == FrictionMode::stuck) {
    const double sa = model_.forces(t_, x_, mode_).holding;
    if (std::abs(sa) > model_.breakaway(t_)) {  // a jump of an input at the kink broke the bearing loose
      const FrictionMode next = sa > 0 ? FrictionMode::forward : FrictionMode::backward;
      tr_.events.push_back({t_, mode_, next});
      ++st.events;
      set_mode(next);
    }
  }
  const double dt = Fixed ? io_.fixed_step : std::min(stepper_.current_time_step(), io_.max_step);
  t_next_ = std::min(p_.next_kink(t_), t_end_);
  stepper_.initialize(x_, t_, std::min(dt, std::max(t_next_ - t_, 0.0)));
  just_switched_ = true;
  return true;
}

/// One step: integrate, locate, sample, switch or pass a kink. False when the run is over.
template <std::size_t N, bool Fixed>
bool DrivetrainRun<N, Fixed>::step() {
  IntegrationStats& st = tr_.stats;
  const double tc = stepper_.current_time();
  if (tc + stepper_.current_time_step() > t_next_) {
    scratch_ = stepper_.current_state();
    stepper_.initialize(scratch_, tc, t_next_ - tc);
  }
  try {
    stepper_.do_step(std::ref(rhs_));
  } catch (const odeint::step_adjustment_error&) {
    st.status = Status::step_failure;
    return false;
  }
  // A NaN error estimate passes odeint's test (NaN > 1 is false): an input that overflows would
  // otherwise be sampled as NaN under Status::ok.
  const State& reached = stepper_.current_state();
  if (!std::all_of(reached.begin(), reached.end(), [](double v) { return std::isfinite(v); })) {
    st.status = Status::step_failure;
    return false;
  }
  if (++st.steps > io_.max_steps) {
    st.status = Status::step_limit;
    return false;
  }
  const double t0 = stepper_.previous_time();
  const double t1 = stepper_.current_time();
  const bool at_kink = t1 >= t_next_ - kink_slack * std::max(1.0, std::abs(t_next_));
  double t_stop = t1;
  bool immediate = false;  // breakaway at the step start
  FrictionMode immediate_direction = FrictionMode::forward;
  bool state_event = false;
  if (!model_.regularized() && !locate(t0, t1, state_event, t_stop, immediate, immediate_direction)) return false;
  // Observer: samples strictly before an event come from this step's dense output.
  while (k_ < n_) {
    const double tk = grid(k_);
    if (state_event ? !(tk < t_stop) : !(tk <= t1)) break;
    if (tk == t1) {
      emit(stepper_.current_state(), tk);
    } else {
      stepper_.calc_state(tk, scratch_);
      emit(scratch_, tk);
    }
  }
  if (state_event) return switch_at_event(t_stop, immediate, immediate_direction);
  just_switched_ = false;
  t_ = t1;
  return at_kink ? pass_kink() : true;
}

template <std::size_t N, bool Fixed>
Trajectory DrivetrainRun<N, Fixed>::run() {
  initial_state();
  t_ = 0;
  t_next_ = std::min(p_.next_kink(t_), t_end_);
  stepper_.initialize(x_, t_, std::min(restart_step_, std::max(t_next_ - t_, 0.0)));
  if (t_end_ <= 0) emit(x_, 0.0);  // a single sample at t = 0
  while (k_ < n_ && step()) {
  }
  IntegrationStats& st = tr_.stats;
  st.end_time = std::max(t_, k_ > 0 ? tr_.t[k_ - 1] : 0.0);
  if (k_ < n_)  // truncated run: keep what was sampled
    for (Vector* v : sampled_signals(tr_, N == 7)) v->conservativeResize(k_);
  st.rhs_evaluations = model_.rhs_calls;
  return std::move(tr_);
}

template <std::size_t N, bool Fixed>
Trajectory run(const Drivetrain& p, const SimulationOptions& o) {
  DrivetrainRun<N, Fixed> r(p, o);
  return r.run();
}

}  // namespace

Trajectory simulate(const Drivetrain& drivetrain, const SimulationOptions& options) {
  validate(drivetrain, "phm::dynamics::simulate: drivetrain");
  validate(options, "phm::dynamics::simulate: options");
  const bool fixed = options.integrator.fixed_step > 0;
  if (options.integrator.track_energy) return fixed ? run<7, true>(drivetrain, options) : run<7, false>(drivetrain, options);
  return fixed ? run<4, true>(drivetrain, options) : run<4, false>(drivetrain, options);
}

}  // namespace phm::dynamics
