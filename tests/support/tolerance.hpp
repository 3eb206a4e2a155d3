// The one tolerance check of the test suite: an absolute and a relative bound, both written at the
// call site, nothing hidden.
//
// Why not Catch2's Approx: in Catch2 2.13 `Approx(x).margin(m)` keeps the default relative epsilon
// (100·FLT_EPSILON ≈ 1.19e-5), so a check written as "1e-12" really accepts ~1e-5·|x|. Here the
// accepted error is exactly
//
//     |actual − expected| ≤ abs + rel·|expected|          (the rule of numpy.isclose)
//
// with both bounds stated by the caller (a field left out is 0, i.e. contributes nothing), and a
// failure message that prints the measured error and the bound. tests/support/check_tolerances.cmake
// (a ctest) rejects any `.margin(` in tests/ that does not also set `.epsilon(0)`.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace phm::test {

// The accepted error: `abs` in the unit of the value, `rel` as a fraction of |expected|.
struct Tol {
  double abs = 0.0;
  double rel = 0.0;
};

// The bound |expected|·rel + abs that `close` accepts.
inline double allowed_error(double expected, Tol tol) { return tol.abs + tol.rel * std::abs(expected); }

// True when |actual − expected| ≤ abs + rel·|expected|; NaN is never close (not even to NaN);
// equal infinities are close.
inline bool close(double actual, double expected, Tol tol) {
  if (std::isnan(actual) || std::isnan(expected)) return false;
  if (actual == expected) return true;  // also equal infinities
  return std::abs(actual - expected) <= allowed_error(expected, tol);
}

// Catch2 matcher: CHECK_THAT(x, IsClose(0.5, {.abs = 1e-12})). Its description names the measured
// error and the bound, so a failure says by how much the tolerance was missed.
class IsCloseMatcher : public Catch::MatcherBase<double> {
 public:
  IsCloseMatcher(double expected, Tol tol) : expected_(expected), tol_(tol) {}
  bool match(const double& actual) const override {
    error_ = std::abs(actual - expected_);
    return close(actual, expected_, tol_);
  }
  std::string describe() const override {
    std::ostringstream os;
    os.precision(17);
    os << "is within " << tol_.abs << " + " << tol_.rel << "*|expected| (= " << allowed_error(expected_, tol_)
       << ") of " << expected_ << "; measured error " << error_;
    return os.str();
  }

 private:
  double expected_;
  Tol tol_;
  mutable double error_ = std::numeric_limits<double>::quiet_NaN();
};

inline IsCloseMatcher IsClose(double expected, Tol tol) { return {expected, tol}; }

}  // namespace phm::test
