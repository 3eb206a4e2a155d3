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

template <std::size_t N, bool Fixed>
Trajectory run(const Drivetrain& p, const SimulationOptions& o) {
  using State = std::array<double, N>;
  const IntegratorOptions& io = o.integrator;
  const Model model(p);

  const auto n = static_cast<Index>(std::llround(o.duration * o.sample_rate));
  const double t_end = static_cast<double>(n - 1) / o.sample_rate;
  auto grid = [&](Index k) { return static_cast<double>(k) / o.sample_rate; };

  Trajectory tr;
  for (Vector* v : {&tr.t, &tr.phi, &tr.omega, &tr.alpha, &tr.motor_phi, &tr.motor_omega, &tr.motor_alpha,
                    &tr.drive_torque, &tr.spring_torque, &tr.friction_torque, &tr.disturbance_torque,
                    &tr.friction_mode})
    v->resize(n);
  if constexpr (N == 7) {
    tr.work.resize(n);
    tr.friction_loss.resize(n);
    tr.damper_loss.resize(n);
  }

  State x{};
  x[0] = o.initial.motor_phi;
  x[1] = o.initial.motor_omega;
  x[2] = p.rigid ? x[0] : o.initial.load_phi;
  x[3] = p.rigid ? x[1] : o.initial.load_omega;

  FrictionMode mode = FrictionMode::stuck;
  if (!model.regularized()) {
    if (x[1] > 0) mode = FrictionMode::forward;
    else if (x[1] < 0) mode = FrictionMode::backward;
    else mode = model.decide(0.0, x);
  }

  Index k = 0;
  auto emit = [&](const State& xs, double tk) {
    const Forces f = model.forces(tk, xs, mode);
    tr.t[k] = tk;
    tr.phi[k] = xs[2];
    tr.omega[k] = xs[3];
    tr.alpha[k] = f.load_acc;
    tr.motor_phi[k] = xs[0];
    tr.motor_omega[k] = xs[1];
    tr.motor_alpha[k] = f.motor_acc;
    tr.drive_torque[k] = f.drive;
    tr.spring_torque[k] = f.spring;
    tr.friction_torque[k] = f.friction;
    tr.disturbance_torque[k] = f.disturbance;
    tr.friction_mode[k] = model.regularized() ? sign_mode(xs[1]) : static_cast<double>(static_cast<int>(mode));
    if constexpr (N == 7) {
      tr.work[k] = xs[4];
      tr.friction_loss[k] = xs[5];
      tr.damper_loss[k] = xs[6];
    }
    ++k;
  };

  auto stepper = [&] {
    if constexpr (Fixed)
      return FixedStepDense<State>(io.fixed_step);
    else
      return odeint::make_dense_output(io.abs_tol, io.rel_tol, io.max_step, odeint::runge_kutta_dopri5<State>());
  }();
  // First step after a restart at an event (the fixed-step mode keeps its step).
  const double restart_step = Fixed ? io.fixed_step : io.initial_step;
  Rhs<N> rhs{&model, mode};
  IntegrationStats& st = tr.stats;

  double t = 0;
  double t_next = std::min(p.next_kink(t), t_end);
  State scratch{};
  stepper.initialize(x, t, std::min(restart_step, std::max(t_next - t, 0.0)));
  bool just_switched = true;
  double last_event_time = -1;
  std::size_t events_at_same_time = 0;

  if (t_end <= 0) {  // a single sample at t = 0
    emit(x, 0.0);
  }
  while (k < n) {
    const double tc = stepper.current_time();
    if (tc + stepper.current_time_step() > t_next) {
      scratch = stepper.current_state();
      stepper.initialize(scratch, tc, t_next - tc);
    }
    try {
      stepper.do_step(std::ref(rhs));
    } catch (const odeint::step_adjustment_error&) {
      st.status = Status::step_failure;
      break;
    }
    if (++st.steps > io.max_steps) {
      st.status = Status::step_limit;
      break;
    }
    const double t0 = stepper.previous_time();
    const double t1 = stepper.current_time();
    const bool at_kink = t1 >= t_next - kink_slack * std::max(1.0, std::abs(t_next));

    // State event of the active friction mode?
    bool state_event = false;
    bool immediate = false;  // breakaway at the step start (see below)
    FrictionMode immediate_direction = FrictionMode::forward;
    double t_stop = t1;
    if (!model.regularized()) {
      const double g0 = model.event_function(t0, stepper.previous_state(), mode);
      const double g1 = model.event_function(t1, stepper.current_state(), mode);
      // A stuck bearing whose guard is already <= 0 at the step start (zero breakaway torque,
      // or a time factor 0 at the start) breaks loose at once: an immediate event at t0.
      immediate = g1 < 0 && !(g0 > 0) && (!just_switched || mode == FrictionMode::stuck);
      if (immediate) {
        state_event = true;
        t_stop = t0;
        stepper.calc_state(t1, scratch);  // direction of the breakaway: the sign of sa just after t0
        immediate_direction = model.forces(t1, scratch, mode).holding >= 0 ? FrictionMode::forward : FrictionMode::backward;
      } else if (g1 < 0 && g0 > 0) {
        auto g = [&](double s) {
          stepper.calc_state(s, scratch);
          return model.event_function(s, scratch, mode);
        };
        const double tol = std::max(io.event_tol, 8 * std::numeric_limits<double>::epsilon() * std::abs(t1));
        std::uintmax_t iterations = 200;
        try {
          const auto bracket = boost::math::tools::toms748_solve(
              g, t0, t1, g0, g1, [tol](double a, double b) { return b - a <= tol; }, iterations);
          t_stop = bracket.second;
        } catch (const std::exception&) {  // a numerical outcome, reported as a status
          st.status = Status::event_failure;
          break;
        }
        state_event = true;
      }
    }

    // Observer: samples strictly before an event come from this step's dense output.
    while (k < n) {
      const double tk = grid(k);
      if (state_event ? !(tk < t_stop) : !(tk <= t1)) break;
      if (tk == t1) {
        emit(stepper.current_state(), tk);
      } else {
        stepper.calc_state(tk, scratch);
        emit(scratch, tk);
      }
    }

    if (state_event) {
      stepper.calc_state(t_stop, x);
      FrictionMode next;
      if (mode == FrictionMode::stuck && immediate) {
        next = immediate_direction;
      } else if (mode == FrictionMode::stuck) {
        next = model.forces(t_stop, x, mode).holding >= 0 ? FrictionMode::forward : FrictionMode::backward;
      } else {
        x[1] = 0;
        if (p.rigid) x[3] = 0;
        next = model.decide(t_stop, x);
      }
      tr.events.push_back({t_stop, mode, next});
      ++st.events;
      events_at_same_time = (t_stop - last_event_time <= 1e-12) ? events_at_same_time + 1 : 0;
      last_event_time = t_stop;
      if (events_at_same_time > 100) {
        st.status = Status::chattering;
        t = t_stop;
        break;
      }
      mode = next;
      rhs.mode = mode;
      t = t_stop;
      just_switched = true;
      if (t_next - t <= kink_slack * std::max(1.0, std::abs(t_next))) {  // the event sits on a kink
        if (t_next >= t_end) {
          while (k < n) emit(x, grid(k));
          break;
        }
        ++st.time_events;
        t_next = std::min(p.next_kink(t), t_end);
      }
      stepper.initialize(x, t, std::min(restart_step, t_next - t));
      continue;
    }
    just_switched = false;
    t = t1;
    if (at_kink) {
      if (t_next >= t_end) {
        while (k < n) emit(stepper.current_state(), grid(k));  // only the last grid point can remain
        t = t_end;
        break;
      }
      ++st.time_events;
      x = stepper.current_state();
      t = t_next;
      if (!model.regularized() && mode == FrictionMode::stuck) {
        const double sa = model.forces(t, x, mode).holding;
        if (std::abs(sa) > model.breakaway(t)) {  // a jump of an input at the kink broke the bearing loose
          const FrictionMode next = sa > 0 ? FrictionMode::forward : FrictionMode::backward;
          tr.events.push_back({t, mode, next});
          ++st.events;
          mode = next;
          rhs.mode = mode;
        }
      }
      const double dt = Fixed ? io.fixed_step : std::min(stepper.current_time_step(), io.max_step);
      t_next = std::min(p.next_kink(t), t_end);
      stepper.initialize(x, t, std::min(dt, std::max(t_next - t, 0.0)));
      just_switched = true;
    }
  }
  st.end_time = std::max(t, k > 0 ? tr.t[k - 1] : 0.0);
  if (k < n) {  // truncated run: keep what was sampled
    for (Vector* v : {&tr.t, &tr.phi, &tr.omega, &tr.alpha, &tr.motor_phi, &tr.motor_omega, &tr.motor_alpha,
                      &tr.drive_torque, &tr.spring_torque, &tr.friction_torque, &tr.disturbance_torque,
                      &tr.friction_mode})
      v->conservativeResize(k);
    if constexpr (N == 7) {
      tr.work.conservativeResize(k);
      tr.friction_loss.conservativeResize(k);
      tr.damper_loss.conservativeResize(k);
    }
  }
  st.rhs_evaluations = model.rhs_calls;
  return tr;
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
