#include <phm/features.hpp>

#include <catch2/catch.hpp>

using phm::Index;
using phm::Vector;
using namespace phm::features;

TEST_CASE("window_layout: reference scenario defaults tile 19 s at 1 kHz into 190 windows of 100 samples", "[features][unit]") {
  const WindowLayout l = window_layout(19000, {});
  REQUIRE(l.count() == 190);
  CHECK(l.starts.front() == 0);
  CHECK(l.starts.back() == 18900);
  for (const Index len : l.lengths) CHECK(len == 100);
}

TEST_CASE("window_layout: remainder is dropped, kept as a short window, or rejected", "[features][unit]") {
  WindowOptions o{.length = 10, .hop = 10, .offset = 3};
  // 3 + 2·10 = 23 samples used, 4 left over.
  const WindowLayout drop = window_layout(27, o);
  REQUIRE(drop.count() == 2);
  CHECK(drop.starts == std::vector<Index>{3, 13});
  o.remainder = Remainder::keep;
  const WindowLayout keep = window_layout(27, o);
  REQUIRE(keep.count() == 3);
  CHECK(keep.starts[2] == 23);
  CHECK(keep.lengths[2] == 4);
  o.remainder = Remainder::reject;
  CHECK_THROWS_WITH(window_layout(27, o), Catch::Contains("leave 4 samples over"));
  CHECK(window_layout(23, o).count() == 2);  // exact tiling is accepted
}

TEST_CASE("window_layout: overlapping windows need no remainder when the last one ends the signal",
          "[features][unit]") {
  WindowOptions o{.length = 10, .hop = 5, .offset = 0, .remainder = Remainder::reject};
  const WindowLayout l = window_layout(30, o);  // starts 0, 5, 10, 15, 20
  REQUIRE(l.count() == 5);
  CHECK(l.starts.back() == 20);
  o.remainder = Remainder::keep;
  const WindowLayout k = window_layout(33, o);  // 3 uncovered samples: window [25, 33)
  REQUIRE(k.count() == 6);
  CHECK(k.starts.back() == 25);
  CHECK(k.lengths.back() == 8);
}

TEST_CASE("WindowOptions::from_seconds: rounds durations to samples", "[features][unit]") {
  const WindowOptions o = WindowOptions::from_seconds(0.1, 0.05, 1000.0, 1.0);
  CHECK(o.length == 100);
  CHECK(o.hop == 50);
  CHECK(o.offset == 1000);
  CHECK_THROWS_WITH(WindowOptions::from_seconds(0.1, 0.0001, 1000.0), Catch::Contains("hop"));
  CHECK_THROWS_WITH(WindowOptions::from_seconds(0.1, 0.1, 0.0), Catch::Contains("sampling rate"));
  CHECK_THROWS_WITH(WindowOptions::from_seconds(-0.1, 0.1, 1000.0), Catch::Contains("length"));
}

TEST_CASE("windows: a column view over the signal without copies", "[features][unit]") {
  Vector x = Vector::LinSpaced(25, 0.0, 24.0);
  const WindowView v = windows(x, {.length = 6, .hop = 4, .offset = 1});
  REQUIRE(v.rows() == 6);
  REQUIRE(v.cols() == 5);  // starts 1, 5, 9, 13, 17 (17 + 6 = 23 <= 25)
  CHECK(v.data() == x.data() + 1);
  CHECK(v(0, 1) == 5.0);
  CHECK(v(5, 4) == 22.0);
}

TEST_CASE("window_layout: bad options and too-short signals are rejected clearly", "[features][unit]") {
  CHECK_THROWS_WITH(window_layout(100, {.length = 0}), Catch::Contains("length must be positive"));
  CHECK_THROWS_WITH(window_layout(100, {.length = 10, .hop = 0}), Catch::Contains("hop must be positive, got 0"));
  CHECK_THROWS_WITH(window_layout(100, {.length = 10, .hop = 10, .offset = -1}), Catch::Contains("offset"));
  CHECK_THROWS_WITH(window_layout(50, {}), Catch::Contains("no full window"));
  CHECK_THROWS_AS(window_layout(50, {}), phm::invalid_argument);
  CHECK(full_window_count(50, {}) == 0);
}
