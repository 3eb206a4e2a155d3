// The number reader of the CSV fast paths (io::parse_csv's numeric rows, io::parse_delimited's
// cells): a plain decimal number read in place with fast_float (libfast-float-dev), which is what
// libstdc++ 12's std::from_chars implements too (the Eisel-Lemire algorithm with an exact
// fallback), without its wrapper: 845 vs 724 MB/s on shortest-round-trip doubles, and parse_csv
// 4.9x -> 5.7x numpy.loadtxt (docs/io.md, "Text" and "Session 9"). Both are correctly rounded, so
// the bits are those of the general path (parse_number); tests/io/csv_fast_path_test.cpp checks them.
#pragma once

#include <fast_float/fast_float.h>

#include <cmath>
#include <system_error>

namespace phm::io::detail {

/// Reads the plain decimal number starting at `p` (a digit or '.' first, after at most one '-', so
/// no "inf" or "nan" text is read) into `value`; returns where it ends, or nullptr when there is no
/// such number or it is beyond the double range. fast_float 3.9 reports no range error: an overflow
/// reads as an infinity (refused here, for the general path to report), an underflow as ±0, which
/// is parse_number's answer for it too.
inline const char* read_decimal(const char* p, const char* end, double& value) noexcept {
  const char* first = p < end && *p == '-' ? p + 1 : p;
  if (first == end || !((*first >= '0' && *first <= '9') || *first == '.')) return nullptr;
  const auto r = fast_float::from_chars(p, end, value);
  if (r.ec != std::errc() || std::isinf(value)) return nullptr;
  return r.ptr;
}

}  // namespace phm::io::detail
