// MSL signal sources: exact values at and between the corners, kinks, ExpSine semantics.
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>

#include <cmath>
#include <limits>
#include <type_traits>

#include "support/tolerance.hpp"

using phm::test::IsClose;

using namespace phm::dynamics;

TEST_CASE("Trapezoid: paper drive has its exact values at and between the corners", "[dynamics][unit]") {
  const auto tr = paper_trapezoid<double>();
  // Exact arithmetic cases (powers of two and exactly representable sums) are compared
  // exactly; the others to 1e-15 (one rounding in τ = t − count·period).
  CHECK(tr(0.0) == -0.125);                          // paper §3.2: at t = 0 the torque is −0.125 N·m
  CHECK_THAT(tr(0.025), IsClose(0.0, {.abs = 1e-15}));     // mid-ramp zero crossing
  CHECK_THAT(tr(0.05), IsClose(0.125, {.abs = 1e-15}));    // top reached at the end of the rise
  CHECK(tr(0.1) == 0.125);
  CHECK_THAT(tr(0.2), IsClose(0.125, {.abs = 1e-15}));     // start of the fall
  CHECK_THAT(tr(0.225), IsClose(0.0, {.abs = 1e-15}));
  CHECK_THAT(tr(0.25), IsClose(-0.125, {.abs = 1e-15}));
  CHECK(tr(0.3) == -0.125);
  CHECK_THAT(tr(0.4), IsClose(-0.125, {.abs = 1e-15}));    // next period
  CHECK_THAT(tr(0.0125), IsClose(-0.0625, {.abs = 1e-15}));  // linear inside the ramp
  CHECK_THAT(tr(0.4 + 0.0125), IsClose(-0.0625, {.abs = 1e-14}));
  CHECK_THAT(tr(7.6 + 0.2125), IsClose(0.0625, {.abs = 1e-13}));  // falling ramp, 19th period
}

TEST_CASE("Trapezoid: MSL start time, nperiod and offset semantics", "[dynamics][unit]") {
  Trapezoid<double> tr{2.0, 0.1, 0.3, 0.1, 1.0, 2, 0.5, 1.0};
  CHECK(tr(0.5) == 0.5);                           // before start_time: offset
  CHECK(tr(1.05) == Approx(1.5).epsilon(1e-14));   // half way up: offset + amplitude/2
  CHECK(tr(1.2) == 2.5);                           // flat top
  CHECK(tr(2.2) == 2.5);                           // second period
  CHECK(tr(3.2) == 0.5);                           // nperiod = 2 exhausted
  tr.nperiod = 0;
  CHECK(tr(1.2) == 0.5);
}

TEST_CASE("Trapezoid: next_kink enumerates every corner once", "[dynamics][unit]") {
  const auto tr = paper_trapezoid<double>();
  double t = 0;
  int count = 0;
  const double expected[] = {0.05, 0.2, 0.25, 0.4, 0.45, 0.6, 0.65, 0.8};
  for (const double e : expected) {
    t = tr.next_kink(t);
    CHECK_THAT(t, IsClose(e, {.abs = 1e-15}));
    ++count;
  }
  // 4 corners per 0.4 s period: 199 kinks in (0, 19.999]
  t = 0;
  count = 0;
  while ((t = tr.next_kink(t)) <= 19.999) ++count;
  CHECK(count == 199);
}

TEST_CASE("ExpSine: zero before its start time, growing with negative damping", "[dynamics][unit]") {
  const ExpSine<double> s{0.002, 10.0, 0.0, -0.161, 0.0, 3.0};
  CHECK(s(2.999) == 0.0);
  CHECK(s(3.0) == 0.0);  // sin(0)
  const double t = 3.0 + 0.025;  // quarter period of 10 Hz: sin = 1
  CHECK(s(t) == Approx(0.002 * std::exp(0.161 * 0.025)).epsilon(1e-13));
  // The Disturbance law equals ExpSine when f_d·t0 is an integer (paper values).
  Drivetrain d;
  d.disturbance.kind = DisturbanceKind::exp_growth;
  for (double tt : {3.01, 5.37, 9.99, 19.5})
    // phase arguments differ by 2π·f_d·t0 = 60π: rounding of ~1e-13 rad on an amplitude <= 0.03
    CHECK_THAT(d.disturbance_torque(tt, {}), IsClose(s(tt), {.abs = 1e-13}));
  CHECK(d.disturbance_torque(2.5, {}) == 0.0);
  CHECK(d.disturbance.amplitude_at(7.305) == Approx(0.004).epsilon(1e-3));  // A = 0.004 near 7.31 s
}

TEST_CASE("Sine and time tables: MSL sine offset and linear interpolation held outside", "[dynamics][unit]") {
  const Sine<double> s{2.0, 1.0, 0.0, 0.5, 1.0};
  CHECK(s(0.5) == 0.5);
  CHECK(s(1.25) == Approx(2.5).epsilon(1e-15));
  const TimeTable table = {{1.0, 2.0}, {3.0, 6.0}};
  CHECK(interpolate_time_table(table, 0.0) == 2.0);
  CHECK(interpolate_time_table(table, 2.0) == 4.0);
  CHECK(interpolate_time_table(table, 9.0) == 6.0);
  CHECK(interpolate_time_table(TimeTable{}, 9.0, 1.0) == 1.0);
  CHECK(time_table_next_kink(table, 1.0) == 3.0);
  CHECK(std::isinf(time_table_next_kink(table, 3.0)));
}

TEST_CASE("BearingFriction: table interpolation, extrapolation and single-row Coulomb", "[dynamics][unit]") {
  BearingFriction f;
  f.tau_pos = {{0, 0}, {1, 2}, {2, 5}, {3, 8}};  // the MSL documentation example
  CHECK(f.sliding_torque(0.5) == 1.0);
  CHECK(f.sliding_torque(2.5) == 6.5);
  CHECK(f.sliding_torque(4.0) == 11.0);  // LastTwoPoints extrapolation
  f.tau_pos = {{0, 0.03}};
  CHECK(f.sliding_torque(123.0) == 0.03);
  f.tau_scale = {{0, 1}, {10, 2}};
  CHECK(f.scale(5) == 1.5);
}

TEMPLATE_TEST_CASE("Trapezoid: the templated source agrees in float and double", "[dynamics][unit]", float, double) {
  const auto tr = paper_trapezoid<TestType>();
  const auto ref = paper_trapezoid<double>();
  for (int i = 0; i < 400; ++i) {
    const double t = 0.001 * i + 0.0005;
    // float: one rounding of t and of τ = t − count·period, amplified by the slope 5 N·m/s
    CHECK_THAT(static_cast<double>(tr(static_cast<TestType>(t))), IsClose(ref(t), {.abs = std::is_same_v<TestType, float> ? 1e-5 : 1e-15}));
  }
}
