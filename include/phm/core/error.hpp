// Error handling rules (docs/error_handling.md):
//  * invalid input at an API boundary  -> throw phm::invalid_argument (message names
//    the function, the argument and the problem, with the values involved);
//  * environment / external failure    -> throw phm::runtime_error (files, FFTW planner);
//  * numerical outcomes (no convergence, step limits) are returned in a status, never thrown.
#ifndef PHM_CORE_ERROR_HPP
#define PHM_CORE_ERROR_HPP

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace phm {

/// The caller passed something the function cannot accept.
class invalid_argument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Something outside the caller's arguments failed (I/O, an external library).
class runtime_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

template <class... Parts>
[[nodiscard]] std::string concat(Parts&&... parts) {
  std::ostringstream os;
  os.precision(17);
  (os << ... << std::forward<Parts>(parts));
  return os.str();
}

/// Cold, out-of-line-friendly throw site: keeps the check sites small.
template <class Error, class... Parts>
[[noreturn]] [[gnu::cold]] [[gnu::noinline]] void raise(Parts&&... parts) {
  throw Error(concat(std::forward<Parts>(parts)...));
}

}  // namespace detail

/// Throw phm::invalid_argument("<where>: <message parts...>") unless `cond` holds.
#define PHM_CHECK(cond, where, ...)                                             \
  do {                                                                          \
    if (!(cond)) ::phm::detail::raise<::phm::invalid_argument>(where, ": ", __VA_ARGS__); \
  } while (false)

/// Reject non-finite values of a scalar argument.
inline void check_finite(double value, const char* where, const char* name) {
  if (!std::isfinite(value)) detail::raise<invalid_argument>(where, ": ", name, " must be finite, got ", value);
}

/// Reject non-finite entries in any Eigen expression or range of doubles.
template <class Range>
void check_all_finite(const Range& values, const char* where, const char* name) {
  long index = 0;
  for (const auto v : values) {
    if (!std::isfinite(static_cast<double>(v)))
      detail::raise<invalid_argument>(where, ": ", name, " contains a non-finite value (", v, ") at flat index ",
                                      index);
    ++index;
  }
}

}  // namespace phm

#endif  // PHM_CORE_ERROR_HPP
