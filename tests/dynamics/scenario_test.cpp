// Scenario runner, modes as data, JSON, bad input.
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>
#include <phm/io.hpp>

#include <cmath>

#include "support/tolerance.hpp"

using phm::test::IsClose;

using namespace phm::dynamics;

namespace {
ScenarioOptions short_run(unsigned threads) {
  ScenarioOptions o;
  o.duration = 3.5;
  o.threads = threads;
  return o;
}
}  // namespace

TEST_CASE("run_scenario: identical output for any thread count", "[dynamics][property]") {
  const auto modes = paper_modes();
  const auto a = run_scenario(Drivetrain{}, modes, short_run(1));
  const auto b = run_scenario(Drivetrain{}, modes, short_run(3));
  REQUIRE(a.size() == 10);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].name == modes[i].name);
    CHECK(a[i].healthy == (i <= 2));
    CHECK(a[i].alpha == b[i].alpha);  // bitwise
    CHECK(a[i].phi == b[i].phi);
    CHECK(a[i].stats.steps == b[i].stats.steps);
  }
}

TEST_CASE("run_scenario: transient dropped, seeded noise of the configured sigma", "[dynamics][unit]") {
  ScenarioOptions o = short_run(2);
  o.duration = 20;
  const std::vector<Mode> modes = {find_mode(paper_modes(), "M0")};
  std::size_t calls = 0;
  const auto r = run_scenario(Drivetrain{}, modes, o, [&](std::string_view, std::size_t done, std::size_t total) {
    ++calls;
    CHECK(done <= total);
  });
  CHECK(calls == 1);
  REQUIRE(r[0].t.size() == 19000);  // 20 s at 1 kHz minus the first second
  CHECK(r[0].t[0] == 1.0);
  CHECK_THAT(r[0].t[18999], IsClose(19.999, {.abs = 1e-12}));
  const phm::Vector noise = r[0].alpha - r[0].alpha_clean;
  const double mean = noise.mean();
  const double sd = std::sqrt((noise.array() - mean).square().mean());
  CHECK(std::abs(mean) < 4.0 / std::sqrt(19000.0));  // 4 standard errors
  CHECK(sd == Approx(1.0).epsilon(0.03));            // σ = 1 rad/s² (reference scenario), ~4 standard errors of sd
  // Same seed, same noise; another seed, other noise; noise 0 = exact model output.
  const auto again = run_scenario(Drivetrain{}, modes, o);
  CHECK(again[0].alpha == r[0].alpha);
  o.seed = 7;
  CHECK(run_scenario(Drivetrain{}, modes, o)[0].alpha != r[0].alpha);
  o.alpha_noise = 0;
  const auto exact = run_scenario(Drivetrain{}, modes, o);
  CHECK(exact[0].alpha == exact[0].alpha_clean);
}

TEST_CASE("run_scenario: per-mode noise streams come from derive_seed(seed, mode_index)", "[dynamics][unit]") {
  ScenarioOptions o = short_run(1);
  const auto modes = paper_modes();
  const auto all = run_scenario(Drivetrain{}, modes, o);
  const ModeRecord single = simulate_mode(Drivetrain{}, modes[4], 4, o);
  CHECK(single.alpha == all[4].alpha);
  phm::Rng rng(phm::derive_seed(42, 4));
  CHECK(all[4].alpha[0] - all[4].alpha_clean[0] == Approx(phm::standard_normal(rng)).epsilon(1e-12));
}

TEST_CASE("run_scenario: sensor-chain and drive-unit FMEA rows change the output", "[dynamics][unit]") {
  ScenarioOptions o = short_run(1);
  o.alpha_noise = 0;
  const std::vector<Mode> modes = {fmea_mode("bearing", 0), fmea_mode("sensor_chain", 1.0, "S"),
                                   fmea_mode("drive_unit", 1.0, "D"), fmea_mode("shaft", 1.0, "H")};
  const auto r = run_scenario(Drivetrain{}, modes, o);
  CHECK(r[1].alpha_clean == r[0].alpha_clean);
  CHECK((r[1].alpha.array() - r[0].alpha.array()).mean() == Approx(1.0).epsilon(1e-12));  // bias 1 rad/s²
  CHECK((r[2].drive_torque.cwiseAbs().maxCoeff()) < 0.125 * 0.7 + 0.0125 + 1e-12);
  CHECK(r[3].disturbance_torque.cwiseAbs().maxCoeff() == Approx(0.006).epsilon(1e-3));
  CHECK(fmea_table().size() == 4);
  CHECK_THROWS_WITH(fmea_mode("gearbox", 0.5), Catch::Contains("unknown component"));
}

TEST_CASE("run_scenario: per-cycle friction jitter is seeded and changes the bearing only", "[dynamics][unit]") {
  ScenarioOptions o = short_run(1);
  o.friction_jitter = 0.1;
  const std::vector<Mode> modes = {find_mode(paper_modes(), "M0")};
  const auto a = run_scenario(Drivetrain{}, modes, o);
  const auto b = run_scenario(Drivetrain{}, modes, o);
  CHECK(a[0].alpha == b[0].alpha);
  o.friction_jitter = 0;
  const auto c = run_scenario(Drivetrain{}, modes, o);
  CHECK(a[0].alpha_clean != c[0].alpha_clean);
  CHECK(a[0].drive_torque == c[0].drive_torque);
}

TEST_CASE("Modes: Table 2 as data, round trip through JSON and the shipped modes_paper.json", "[dynamics][unit]") {
  const auto modes = paper_modes();
  REQUIRE(modes.size() == 10);
  const double taus[] = {0.030, 0.033, 0.036, 0.039, 0.042, 0.036, 0.039, 0.042, 0.050, 0.060};
  for (std::size_t i = 0; i < 10; ++i) CHECK(modes[i].bearing_tau == taus[i]);
  CHECK(modes[5].disturbance.kind == DisturbanceKind::constant);
  CHECK(modes[6].disturbance.amplitude == 0.006);
  CHECK(modes[9].disturbance.kind == DisturbanceKind::exp_growth);
  CHECK(modes[9].disturbance.initial_amplitude == 0.002);
  CHECK(modes[9].disturbance.growth_rate == 0.161);
  CHECK(modes[9].disturbance.start_time == 3.0);
  const auto back = modes_from_json(modes_document(modes));
  CHECK(modes_to_json(back) == modes_to_json(modes));
  const auto shipped = modes_from_json(phm::io::read_json(std::string(PHM_TEST_DATA_DIR) + "/../../examples/configs/modes_paper.json"));
  CHECK(modes_to_json(shipped) == modes_to_json(modes));
}

TEST_CASE("JSON: drivetrain, scenario and config round trip", "[dynamics][unit]") {
  Drivetrain d;
  d.friction.tau_pos = {{0, 0.03}, {1, 0.05}};
  d.friction.tau_scale = {{0, 1}, {20, 2}};
  d.drive.ripple_amplitude = 0.01;
  d.disturbance.kind = DisturbanceKind::schedule;
  d.disturbance.schedule = {{0, 0}, {20, 0.01}};
  const auto j = drivetrain_to_json(d);
  CHECK(drivetrain_to_json(drivetrain_from_json(j)) == j);
  ScenarioOptions s;
  s.seed = 1234567890123ULL;
  s.integrator.rel_tol = 1e-9;
  CHECK(scenario_to_json(scenario_from_json(scenario_to_json(s))) == scenario_to_json(s));
  const Config c = config_from_json({{"scenario", {{"duration", 5}}}, {"features", {{"window", 100}}}});
  CHECK(c.scenario.duration == 5);
  CHECK(c.modes.size() == 10);
  CHECK(config_to_json(config_from_json(config_to_json(c))) == config_to_json(c));
  // A run of the default drivetrain read from {} equals the default
  CHECK(drivetrain_to_json(drivetrain_from_json(nlohmann::json::object())) == drivetrain_to_json(Drivetrain{}));
}

TEST_CASE("JSON: unknown keys and bad values are rejected with the key named", "[dynamics][unit]") {
  using nlohmann::json;
  CHECK_THROWS_WITH(drivetrain_from_json(json{{"motor_inertia", -1}}),
                    "drivetrain.motor_inertia: must be positive, got -1");
  CHECK_THROWS_WITH(drivetrain_from_json(json{{"motor_inertai", 1}}), Catch::StartsWith("drivetrain.motor_inertai: unknown key"));
  CHECK_THROWS_WITH(drivetrain_from_json(json{{"drive", {{"trapezoid", {{"period", 0}}}}}}),
                    Catch::StartsWith("drivetrain.drive.trapezoid.period: must be positive, got 0"));
  CHECK_THROWS_WITH(drivetrain_from_json(json{{"friction", {{"peak", 0.5}}}}),
                    "drivetrain.friction.peak: must be >= 1, got 0.5");
  CHECK_THROWS_WITH(drivetrain_from_json(json{{"friction", {{"law", "karnopp"}}}}),
                    Catch::Contains("drivetrain.friction.law: unknown value \"karnopp\""));
  CHECK_THROWS_WITH(drivetrain_from_json(json{{"stiffness", "stiff"}}),
                    "drivetrain.stiffness: must be a number, got \"stiff\"");
  CHECK_THROWS_WITH(scenario_from_json(json{{"seed", -1}}), "scenario.seed: must be a non-negative integer, got -1");
  CHECK_THROWS_WITH(scenario_from_json(json{{"transient", 30}}), Catch::StartsWith("scenario.transient: must be shorter"));
  CHECK_THROWS_WITH(modes_from_json(json::array({{{"name", "A"}}, {{"name", "A"}}})),
                    Catch::Contains("duplicate mode name \"A\""));
  CHECK_THROWS_WITH(modes_from_json(json::array({{{"name", "A"}, {"bearing_tau", -0.1}}})),
                    "modes[0].bearing_tau: must be non-negative, got -0.10000000000000001");
  CHECK_THROWS_WITH(modes_from_json(json::array({{{"bearing_tau", 0.1}}})), "modes[0].name: is required");
  CHECK_THROWS_WITH(find_mode(paper_modes(), "M10"), Catch::Contains("unknown mode \"M10\" (known: M0, M1"));
}

TEST_CASE("simulate: bad parameters are rejected with clear messages", "[dynamics][unit]") {
  Drivetrain d;
  d.motor_inertia = -1;
  CHECK_THROWS_AS(simulate(d), phm::invalid_argument);
  CHECK_THROWS_WITH(simulate(d), "phm::dynamics::simulate: drivetrain.motor_inertia: must be positive, got -1");
  d = Drivetrain{};
  d.drive.trapezoid.period = 0;
  CHECK_THROWS_WITH(simulate(d), Catch::Contains("drive.trapezoid.period: must be positive, got 0"));
  d = Drivetrain{};
  d.damping = std::nan("");
  CHECK_THROWS_WITH(simulate(d), Catch::Contains("drivetrain.damping: must be finite, got nan"));
  d = Drivetrain{};
  d.friction.tau_pos = {{0, 0.03}, {0, 0.04}};
  CHECK_THROWS_WITH(simulate(d), Catch::Contains("tau_pos[1]: speeds must be strictly increasing"));
  d = Drivetrain{};
  d.drive.kind = DriveKind::custom;
  CHECK_THROWS_WITH(simulate(d), Catch::Contains("drive.custom: kind is custom but no callable"));
  SimulationOptions o;
  o.sample_rate = 0;
  CHECK_THROWS_WITH(simulate(Drivetrain{}, o), Catch::Contains("options.sample_rate: must be positive, got 0"));
  o = SimulationOptions{};
  o.integrator.rel_tol = -1;
  CHECK_THROWS_WITH(simulate(Drivetrain{}, o), Catch::Contains("integrator.rel_tol: must be non-negative"));
}

TEST_CASE("simulate: user callables for the drive and the disturbance", "[dynamics][unit]") {
  Drivetrain a;
  Drivetrain b;
  b.drive.kind = DriveKind::custom;
  const auto tr = paper_trapezoid<double>();
  b.drive.custom = [tr](double t) { return tr(t); };
  for (double t = 0.05; t < 2.0; t += 0.4)
    for (double c : {0.0, 0.15, 0.2, 0.35}) b.drive.custom_kinks.push_back(t + c);
  std::sort(b.drive.custom_kinks.begin(), b.drive.custom_kinks.end());
  b.disturbance.kind = DisturbanceKind::custom;
  b.disturbance.custom = [](double, const DrivetrainState&) { return 0.0; };
  SimulationOptions o;
  o.duration = 2;
  const auto ta = simulate(a, o);
  const auto tb = simulate(b, o);
  CHECK((ta.alpha - tb.alpha).cwiseAbs().maxCoeff() < 1e-9);  // same model, kinks at rounding-different times
  CHECK_THROWS_WITH(drivetrain_to_json(b), Catch::Contains("cannot be written to JSON"));
}

TEST_CASE("to_table: the CSV layout of phm simulate starts with t,phi,omega,alpha", "[dynamics][unit]") {
  ScenarioOptions o;
  o.duration = 1.5;
  const auto r = simulate_mode(Drivetrain{}, paper_modes()[0], 0, o);
  const auto t = to_table(r);
  REQUIRE(t.cols() >= 4);
  CHECK(t.names()[0] == "t");
  CHECK(t.names()[1] == "phi");
  CHECK(t.names()[2] == "omega");
  CHECK(t.names()[3] == "alpha");
  CHECK(t.rows() == 500);
  CHECK(t.column("alpha") == r.alpha);
}
