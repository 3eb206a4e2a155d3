// Scenario generation: per-mode runs in parallel, transient dropped, seeded noise on α.
#include <phm/dynamics/scenario.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

namespace phm::dynamics {

namespace {

double jitter_period(const Drive& d) {
  if (d.kind == DriveKind::trapezoid) return d.trapezoid.period;
  if (d.kind == DriveKind::sine) return 1.0 / d.sine.frequency;
  return 1.0;
}

/// Per-period friction jitter: a factor 1 + σ·N(0,1) at every period start, linearly
/// interpolated, multiplied onto the existing time factor (sampled at the same instants).
void add_jitter(Drivetrain& d, double sigma, double duration, std::uint64_t seed) {
  Rng rng(seed);
  const double period = jitter_period(d.drive);
  const double start = d.drive.kind == DriveKind::trapezoid ? d.drive.trapezoid.start_time : 0.0;
  TimeTable table;
  for (double k = 0;; k += 1) {
    const double t = start + k * period;
    if (t > duration + period) break;
    const double factor = std::max(0.0, 1 + sigma * standard_normal(rng));
    table.push_back({t, factor * d.friction.scale(t)});
  }
  d.friction.tau_scale = std::move(table);
}

Vector tail(const Vector& v, Index first) { return v.tail(v.size() - first); }

}  // namespace

ModeRecord simulate_mode(const Drivetrain& base, const Mode& mode, std::size_t mode_index,
                         const ScenarioOptions& options) {
  validate(options, "phm::dynamics::simulate_mode: options");
  Drivetrain d = apply_mode(base, mode);
  const std::uint64_t stream = derive_seed(options.seed, mode_index);
  if (options.friction_jitter > 0) add_jitter(d, options.friction_jitter, options.duration, derive_seed(stream, 1));

  SimulationOptions so;
  so.duration = options.duration;
  so.sample_rate = options.sample_rate;
  so.integrator = options.integrator;
  const Trajectory tr = simulate(d, so);

  ModeRecord r;
  r.name = mode.name;
  r.healthy = mode.healthy;
  r.mode_index = mode_index;
  r.stats = tr.stats;
  // First grid index at or after the transient (a tiny slack absorbs k/fs rounding).
  Index first = static_cast<Index>(std::ceil(options.transient * options.sample_rate - 1e-9));
  first = std::min<Index>(first, tr.t.size());
  r.t = tail(tr.t, first);
  r.phi = tail(tr.phi, first);
  r.omega = tail(tr.omega, first);
  r.alpha_clean = tail(tr.alpha, first);
  r.motor_phi = tail(tr.motor_phi, first);
  r.motor_omega = tail(tr.motor_omega, first);
  r.motor_alpha = tail(tr.motor_alpha, first);
  r.drive_torque = tail(tr.drive_torque, first);
  r.friction_torque = tail(tr.friction_torque, first);
  r.disturbance_torque = tail(tr.disturbance_torque, first);
  r.friction_mode = tail(tr.friction_mode, first);

  r.alpha = r.alpha_clean.array() + mode.alpha_bias;
  const double sigma0 = options.alpha_noise * mode.noise_scale;
  if (sigma0 > 0) {
    Rng rng(stream);
    for (Index i = 0; i < r.alpha.size(); ++i)
      r.alpha[i] += sigma0 * (1 + mode.noise_growth * r.t[i]) * standard_normal(rng);
  }
  return r;
}

io::Table to_table(const ModeRecord& r) {
  // The CSV layout of `phm simulate` (docs/file_formats.md), in column order.
  static constexpr std::array<std::pair<const char*, Vector ModeRecord::*>, 12> columns{{
      {"t", &ModeRecord::t},
      {"phi", &ModeRecord::phi},
      {"omega", &ModeRecord::omega},
      {"alpha", &ModeRecord::alpha},
      {"alpha_clean", &ModeRecord::alpha_clean},
      {"motor_phi", &ModeRecord::motor_phi},
      {"motor_omega", &ModeRecord::motor_omega},
      {"motor_alpha", &ModeRecord::motor_alpha},
      {"drive_torque", &ModeRecord::drive_torque},
      {"friction_torque", &ModeRecord::friction_torque},
      {"disturbance_torque", &ModeRecord::disturbance_torque},
      {"friction_mode", &ModeRecord::friction_mode},
  }};
  io::Table t;
  for (const auto& [name, member] : columns) t.add_column(name, r.*member);
  return t;
}

std::vector<ModeRecord> run_scenario(const Drivetrain& base, const std::vector<Mode>& modes,
                                     const ScenarioOptions& options, const ProgressCallback& progress) {
  validate(options, "phm::dynamics::run_scenario: options");
  validate(base, "phm::dynamics::run_scenario: drivetrain");
  validate(modes, "phm::dynamics::run_scenario: modes");
  for (const auto& m : modes) validate(apply_mode(base, m), "phm::dynamics::run_scenario: mode " + m.name);

  std::vector<ModeRecord> records(modes.size());
  unsigned threads = options.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : options.threads;
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, modes.size()));

  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::condition_variable cv;
  std::size_t done = 0;
  std::exception_ptr error;

  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= modes.size()) return;
      try {
        records[i] = simulate_mode(base, modes[i], i, options);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
      }
      {
        std::lock_guard lock(mutex);
        ++done;
      }
      cv.notify_one();
    }
  };

  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned w = 0; w < threads; ++w) pool.emplace_back(worker);
  {
    std::unique_lock lock(mutex);
    std::size_t reported = 0;
    while (reported < modes.size()) {
      cv.wait(lock, [&] { return done > reported; });
      const std::size_t now = done;
      lock.unlock();
      for (std::size_t r = reported + 1; r <= now; ++r) {
        if (!progress) continue;
        try {
          progress("simulate", r, modes.size());
        } catch (...) {  // never leave the workers unjoined; rethrown below
          std::lock_guard guard(mutex);
          if (!error) error = std::current_exception();
        }
      }
      reported = now;
      lock.lock();
    }
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return records;
}

}  // namespace phm::dynamics
