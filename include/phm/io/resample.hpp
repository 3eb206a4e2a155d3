// Sample-rate conversion of recordings with libsamplerate (Secret Rabbit Code, E. de Castro
// Lopo; band-limited sinc interpolation after J. O. Smith, "Digital Audio Resampling", 1984):
// bring two recordings to one rate (docs/io.md, "Resampling"). Optional at build time
// (PHM_HAVE_SAMPLERATE, Debian libsamplerate0-dev); without it resample() throws naming the package.
#ifndef PHM_IO_RESAMPLE_HPP
#define PHM_IO_RESAMPLE_HPP

#include <phm/core.hpp>

#include <string_view>

namespace phm::io {

class Table;

/// libsamplerate's converters: sinc_best (SRC_SINC_BEST_QUALITY, 97 % bandwidth, 145 dB SNR),
/// sinc_medium (90 %, 121 dB), sinc_fastest (80 %, 97 dB); the SNR is the converter's in float.
enum class ResampleQuality { sinc_best, sinc_medium, sinc_fastest };

/// True when phm was built with libsamplerate.
[[nodiscard]] bool resampling_available() noexcept;

/**
 * Each column of `x` (N samples at `from_hz`) converted to `to_hz`: round(N · to/from) rows, row k
 * at time k / to_hz like row n at n / from_hz (libsamplerate compensates its filter delay; the
 * first and last filter lengths see the zeros beyond the ends). libsamplerate computes in single
 * precision, so the result carries float rounding (relative ~1e-7) on top of the converter's error.
 * @throws phm::invalid_argument for rates that are not positive and finite, a ratio outside
 *         libsamplerate's 1/256..256, or non-finite samples (naming the column and row);
 *         phm::runtime_error when phm was built without libsamplerate.
 */
[[nodiscard]] Matrix resample(const Eigen::Ref<const Matrix>& x, double from_hz, double to_hz,
                              ResampleQuality quality = ResampleQuality::sinc_best);

/// A table at `from_hz` converted to `to_hz`: every numeric column resampled, except a time column
/// `time_column` (if present), which is rebuilt as t0 + k / to_hz. A text column (labels) cannot be
/// resampled and is refused naming it. `where` prefixes the messages.
[[nodiscard]] Table resample_table(const Table& table, double from_hz, double to_hz, std::string_view time_column,
                                   std::string_view where, ResampleQuality quality = ResampleQuality::sinc_best);

}  // namespace phm::io

#endif  // PHM_IO_RESAMPLE_HPP
