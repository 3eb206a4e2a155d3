// phm::features windowing: layout of fixed windows over a signal.
#include <phm/features/windowing.hpp>

#include <algorithm>
#include <cmath>

namespace phm::features {

namespace {

Index samples_of(double seconds, double fs, const char* where, const char* name) {
  PHM_CHECK(std::isfinite(seconds) && seconds >= 0.0, where, name, " must be a finite duration >= 0 s, got ", seconds);
  const double n = std::round(seconds * fs);
  PHM_CHECK(n < 9.0e15, where, name, " = ", seconds, " s is too long at fs = ", fs, " Hz");
  return static_cast<Index>(n);
}

}  // namespace

WindowOptions WindowOptions::from_seconds(double length_s, double hop_s, double fs, double offset_s,
                                          Remainder remainder) {
  constexpr const char* where = "phm::features::WindowOptions::from_seconds";
  PHM_CHECK(std::isfinite(fs) && fs > 0.0, where, "sampling rate fs must be positive and finite, got ", fs, " Hz");
  WindowOptions o;
  o.length = samples_of(length_s, fs, where, "length");
  o.hop = samples_of(hop_s, fs, where, "hop");
  o.offset = samples_of(offset_s, fs, where, "offset");
  o.remainder = remainder;
  PHM_CHECK(o.length > 0, where, "length = ", length_s, " s is less than half a sample at fs = ", fs, " Hz");
  PHM_CHECK(o.hop > 0, where, "hop = ", hop_s, " s is less than half a sample at fs = ", fs, " Hz");
  return o;
}

void WindowOptions::validate(const char* where) const {
  PHM_CHECK(length > 0, where, "window length must be positive, got ", length, " samples");
  PHM_CHECK(hop > 0, where, "window hop must be positive, got ", hop, " samples");
  PHM_CHECK(offset >= 0, where, "window offset must be >= 0, got ", offset, " samples");
  PHM_CHECK(remainder == Remainder::drop || remainder == Remainder::keep || remainder == Remainder::reject, where,
            "unknown remainder policy ", static_cast<int>(remainder));
}

Index full_window_count(Index n, const WindowOptions& options) {
  options.validate("phm::features::full_window_count");
  if (n < options.offset + options.length) return 0;
  return (n - options.offset - options.length) / options.hop + 1;
}

WindowLayout window_layout(Index n, const WindowOptions& options) {
  constexpr const char* where = "phm::features::window_layout";
  options.validate(where);
  PHM_CHECK(n >= 0, where, "signal length must be >= 0, got ", n);
  const Index count = full_window_count(n, options);
  PHM_CHECK(count > 0, where, "the signal has ", n, " samples, fewer than offset + window length = ", options.offset,
            " + ", options.length, " = ", options.offset + options.length, ": no full window");
  WindowLayout layout;
  layout.starts.reserve(static_cast<std::size_t>(count) + 1);
  layout.lengths.reserve(static_cast<std::size_t>(count) + 1);
  for (Index k = 0; k < count; ++k) {
    layout.starts.push_back(options.offset + k * options.hop);
    layout.lengths.push_back(options.length);
  }
  // The remainder: samples after the last full window (and, with gaps, after the next start) that
  // no full window covers. Remainder::keep adds the next window, truncated at the end of the signal.
  const Index next_start = options.offset + count * options.hop;
  const Index covered_end = options.offset + (count - 1) * options.hop + options.length;
  const Index left = n - std::max(next_start, covered_end);
  if (left > 0 && options.remainder == Remainder::reject)
    detail::raise<invalid_argument>(where, ": the signal has ", n, " samples; windows of ", options.length,
                                    " with hop ", options.hop, " from offset ", options.offset, " leave ", left,
                                    " samples over (Remainder::reject)");
  if (left > 0 && options.remainder == Remainder::keep) {
    layout.starts.push_back(next_start);
    layout.lengths.push_back(n - next_start);
  }
  return layout;
}

WindowView windows(const Eigen::Ref<const Vector>& signal, const WindowOptions& options) {
  constexpr const char* where = "phm::features::windows";
  options.validate(where);
  const Index count = full_window_count(signal.size(), options);
  PHM_CHECK(count > 0, where, "the signal has ", signal.size(), " samples, fewer than offset + window length = ",
            options.offset, " + ", options.length, ": no full window");
  if (options.remainder == Remainder::reject) (void)window_layout(signal.size(), options);  // throws on a tail
  return WindowView(signal.data() + options.offset, options.length, count, Eigen::OuterStride<>(options.hop));
}

}  // namespace phm::features
