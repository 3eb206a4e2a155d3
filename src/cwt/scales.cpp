// Scale grids: voices per octave between frequency limits, TC98 power-of-two scales.
#include <phm/cwt/scales.hpp>

#include <cmath>

namespace phm::cwt {

Vector octave_frequencies(double fmin, double fmax, double voices) {
  constexpr const char* where = "phm::cwt::octave_frequencies";
  PHM_CHECK(std::isfinite(fmin) && fmin > 0.0, where, "fmin must be finite and > 0 Hz, got ", fmin);
  PHM_CHECK(std::isfinite(fmax) && fmax >= fmin, where, "fmax must be finite and >= fmin (", fmin, " Hz), got ", fmax);
  PHM_CHECK(std::isfinite(voices) && voices > 0.0 && voices <= 1024.0, where,
            "voices per octave must be in (0, 1024], got ", voices);
  const auto last = static_cast<Index>(std::floor(voices * std::log2(fmax / fmin) + 1e-9));
  Vector f(last + 1);
  for (Index j = 0; j <= last; ++j) f[j] = fmin * std::exp2(static_cast<double>(j) / voices);
  return f;
}

Vector scales_from_frequency_range(const Wavelet& wavelet, double fmin, double fmax, double voices,
                                   double sampling_rate) {
  constexpr const char* where = "phm::cwt::scales_from_frequency_range";
  PHM_CHECK(std::isfinite(sampling_rate) && sampling_rate > 0.0, where,
            "sampling_rate must be finite and > 0 Hz, got ", sampling_rate);
  PHM_CHECK(fmax <= 0.5 * sampling_rate, where, "fmax = ", fmax, " Hz is above the Nyquist frequency ",
            0.5 * sampling_rate, " Hz (sampling_rate ", sampling_rate, " Hz)");
  const Vector f = octave_frequencies(fmin, fmax, voices);
  Vector s(f.size());
  for (Index j = 0; j < f.size(); ++j) s[j] = frequency_to_scale(wavelet, f[j]);
  return s;
}

Vector power_scales(double s0, double dj, Index count) {
  constexpr const char* where = "phm::cwt::power_scales";
  PHM_CHECK(std::isfinite(s0) && s0 > 0.0, where, "s0 must be finite and > 0 s, got ", s0);
  PHM_CHECK(std::isfinite(dj) && dj > 0.0, where, "dj must be finite and > 0, got ", dj);
  PHM_CHECK(count >= 1, where, "count must be >= 1, got ", count);
  Vector s(count);
  for (Index j = 0; j < count; ++j) s[j] = s0 * std::exp2(static_cast<double>(j) * dj);
  return s;
}

Index tc98_scale_count(Index signal_length, double sampling_rate, double s0, double dj) {
  constexpr const char* where = "phm::cwt::tc98_scale_count";
  PHM_CHECK(signal_length >= 1, where, "signal_length must be >= 1, got ", signal_length);
  PHM_CHECK(std::isfinite(sampling_rate) && sampling_rate > 0.0, where,
            "sampling_rate must be finite and > 0 Hz, got ", sampling_rate);
  PHM_CHECK(std::isfinite(s0) && s0 > 0.0, where, "s0 must be finite and > 0 s, got ", s0);
  PHM_CHECK(std::isfinite(dj) && dj > 0.0, where, "dj must be finite and > 0, got ", dj);
  const double duration = static_cast<double>(signal_length) / sampling_rate;
  PHM_CHECK(duration >= s0, where, "s0 = ", s0, " s exceeds the signal duration ", duration, " s");
  return static_cast<Index>(std::floor(std::log2(duration / s0) / dj + 1e-12)) + 1;
}

Vector frequencies_of(const Wavelet& wavelet, const Eigen::Ref<const Vector>& scales) {
  Vector f(scales.size());
  for (Index j = 0; j < scales.size(); ++j) f[j] = scale_to_frequency(wavelet, scales[j]);
  return f;
}

}  // namespace phm::cwt
