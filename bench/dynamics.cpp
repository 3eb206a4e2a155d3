// Benchmarks of phm::dynamics. The headline figure is simulated seconds per wall-clock
// second for the reference scenario: all ten modes of Table 2, 20 s each at 1 kHz with exact
// friction events, on ONE thread (issue 8 goal: < 0.5 s, i.e. > 400 simulated s/s).
// bench/peers/dynamics_peer.py runs the same model in SciPy and prints the ratios.
#include <phm/dynamics.hpp>

#include <benchmark/benchmark.h>

#include <vector>

namespace dyn = phm::dynamics;

static void BM_reference_scenario(benchmark::State& state) {
  dyn::ScenarioOptions o;
  o.threads = static_cast<unsigned>(state.range(0));
  const auto modes = dyn::paper_modes();
  std::size_t steps = 0, events = 0;
  for (auto _ : state) {
    auto records = dyn::run_scenario(dyn::Drivetrain{}, modes, o);
    steps = 0;
    events = 0;
    for (const auto& r : records) {
      steps += r.stats.steps;
      events += r.stats.events;
    }
    benchmark::DoNotOptimize(records.data());
  }
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(static_cast<double>(modes.size()) * o.duration * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["events"] = static_cast<double>(events);
}
BENCHMARK(BM_reference_scenario)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// One mode, 20 s, no noise; range(0) = mode index, range(1) = −log10(rel_tol).
static void BM_mode(benchmark::State& state) {
  const auto modes = dyn::paper_modes();
  const dyn::Drivetrain d = dyn::apply_mode(dyn::Drivetrain{}, modes[static_cast<std::size_t>(state.range(0))]);
  dyn::SimulationOptions o;
  o.integrator.rel_tol = std::pow(10.0, -static_cast<double>(state.range(1)));
  o.integrator.abs_tol = o.integrator.rel_tol * 1e-2;
  std::size_t steps = 0;
  for (auto _ : state) {
    auto tr = dyn::simulate(d, o);
    steps = tr.stats.steps;
    benchmark::DoNotOptimize(tr.alpha.data());
  }
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(o.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_mode)->Args({0, 8})->Args({9, 8})->Args({9, 6})->Args({9, 10})->Unit(benchmark::kMillisecond)->UseRealTime();

/// Fixed-step mode (range(0) = step in µs), 20 s of M9, for comparison with BM_mode/9/8.
static void BM_fixed_step(benchmark::State& state) {
  const dyn::Drivetrain d = dyn::apply_mode(dyn::Drivetrain{}, dyn::paper_modes()[9]);
  dyn::SimulationOptions o;
  o.integrator.fixed_step = static_cast<double>(state.range(0)) * 1e-6;
  for (auto _ : state) {
    auto tr = dyn::simulate(d, o);
    benchmark::DoNotOptimize(tr.alpha.data());
  }
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(o.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_fixed_step)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The regularized (approximate) friction law, 2 s of M0: shows its stiffness cost.
static void BM_regularized(benchmark::State& state) {
  dyn::Drivetrain d;
  d.friction.law = dyn::FrictionLaw::regularized;
  d.friction.regularization_speed = std::pow(10.0, -static_cast<double>(state.range(0)));
  dyn::SimulationOptions o;
  o.duration = 2;
  for (auto _ : state) {
    auto tr = dyn::simulate(d, o);
    benchmark::DoNotOptimize(tr.alpha.data());
  }
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(o.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_regularized)->Arg(3)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Component library: a three-inertia chain with two friction elements (a bearing on the motor,
/// a clutch between the second and third inertia), springs between, sine drive; 10 s sampled at
/// 1 kHz. Goal: >= 1000 simulated s per wall-clock s.
static void BM_three_inertia_chain(benchmark::State& state) {
  namespace rot = dyn::rotational;
  rot::Model m;
  auto drive = m.add(rot::Torque{.name = "drive", .tau = dyn::Sine<double>{2.0, 1.5, 0.0, 0.0, 0.0}});
  auto j1 = m.add(rot::Inertia{.name = "j1", .J = 0.01});
  auto bearing = m.add(rot::BearingFriction{.name = "bearing", .tau_pos = {{0.0, 0.3}, {10.0, 0.4}}, .peak = 1.2});
  auto s1 = m.add(rot::SpringDamper{.name = "s1", .c = 200, .d = 0.2});
  auto j2 = m.add(rot::Inertia{.name = "j2", .J = 0.05});
  auto clutch = m.add(rot::Clutch{.name = "clutch", .fn_max = 2, .f_normalized = dyn::Sine<double>{0.5, 0.5, 0.0, 0.5, 0.0}});
  auto j3 = m.add(rot::Inertia{.name = "j3", .J = 0.1});
  auto s3 = m.add(rot::Damper{.name = "load_damper", .d = 0.05});
  auto fixed = m.add(rot::Fixed{.name = "housing"});
  m.connect(drive.flange(), j1.a);
  m.connect(j1.b, bearing.a);
  m.connect(j1.b, s1.a);
  m.connect(s1.b, j2.a);
  m.connect(j2.b, clutch.a);
  m.connect(clutch.b, j3.a);
  m.connect(j3.b, s3.a);
  m.connect(s3.b, fixed.flange());
  rot::Options o;
  o.duration = 10;
  o.sample_rate = 1000;
  std::size_t steps = 0, events = 0;
  for (auto _ : state) {
    auto r = rot::simulate(m, o);
    steps = r.steps;
    events = r.events.size();
    benchmark::DoNotOptimize(r.values.data());
  }
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(o.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["events"] = static_cast<double>(events);
}
BENCHMARK(BM_three_inertia_chain)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The drivetrain preset assembled from components (generic engine), 20 s of M9, against BM_mode/9/8.
static void BM_preset_from_components(benchmark::State& state) {
  const dyn::Drivetrain d = dyn::apply_mode(dyn::Drivetrain{}, dyn::paper_modes()[9]);
  const auto model = dyn::rotational::drivetrain_model(d);
  dyn::rotational::Options o;
  o.duration = 20;
  o.max_step = 1e-3;
  for (auto _ : state) {
    auto r = dyn::rotational::simulate(model, o);
    benchmark::DoNotOptimize(r.values.data());
  }
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(o.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_preset_from_components)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The preset through the component engine for the whole reference scenario: all ten modes of
/// Table 2, 20 s each at 1 kHz, one thread, library time only (models built outside the loop);
/// compare with BM_reference_scenario/1 (the specialised four-state path) in the same run.
static void BM_preset_scenario_components(benchmark::State& state) {
  std::vector<dyn::rotational::Model> models;
  for (const auto& mode : dyn::paper_modes()) models.push_back(dyn::rotational::drivetrain_model(dyn::apply_mode(dyn::Drivetrain{}, mode)));
  dyn::rotational::Options o;
  o.duration = 20;
  o.max_step = 1e-3;  // as the specialised path (docs/dynamics.md §3)
  for (auto _ : state) {
    for (const auto& m : models) {
      auto r = dyn::rotational::simulate(m, o);
      benchmark::DoNotOptimize(r.values.data());
    }
  }
  state.counters["simulated_s_per_s"] = benchmark::Counter(
      static_cast<double>(models.size()) * o.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_preset_scenario_components)->Unit(benchmark::kMillisecond)->UseRealTime();

/// MSL LossyGearDemo1 loaded from its model file's equivalent C++ builder, repeated to 10 s of
/// simulated time per iteration (20 runs of 0.5 s): the LossyGear's stuck/rolling events.
static void BM_lossy_gear_demo(benchmark::State& state) {
  const auto e = dyn::rotational::msl::lossy_gear_demo1();
  for (auto _ : state) {
    for (int k = 0; k < 20; ++k) {
      auto r = dyn::rotational::simulate(e.model, e.options);
      benchmark::DoNotOptimize(r.values.data());
    }
  }
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(20 * e.options.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_lossy_gear_demo)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
