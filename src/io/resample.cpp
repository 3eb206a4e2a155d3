// Sample-rate conversion through libsamplerate (phm/io/resample.hpp).
#include <phm/io.hpp>
#include <phm/io/resample.hpp>

#include <cmath>
#include <vector>

#ifdef PHM_HAVE_SAMPLERATE
#include <samplerate.h>
#endif

namespace phm::io {

bool resampling_available() noexcept {
#ifdef PHM_HAVE_SAMPLERATE
  return true;
#else
  return false;
#endif
}

namespace {

void check_rates(double from_hz, double to_hz) {
  for (const double r : {from_hz, to_hz})
    PHM_CHECK(r > 0.0 && std::isfinite(r), "phm::io::resample", "sampling rates must be positive and finite, got ",
              from_hz, " Hz -> ", to_hz, " Hz");
  const double ratio = to_hz / from_hz;
  // libsamplerate's SRC_MAX_RATIO (src_is_valid_ratio): 256 either way.
  PHM_CHECK(ratio >= 1.0 / 256.0 && ratio <= 256.0, "phm::io::resample", "the ratio ", to_hz, " / ", from_hz, " = ",
            ratio, " is outside libsamplerate's 1/256 .. 256");
}

}  // namespace

Matrix resample(const Eigen::Ref<const Matrix>& x, double from_hz, double to_hz, ResampleQuality quality) {
  check_rates(from_hz, to_hz);
  for (Index j = 0; j < x.cols(); ++j)
    for (Index i = 0; i < x.rows(); ++i)
      PHM_CHECK(std::isfinite(x(i, j)), "phm::io::resample", "column ", j + 1, ", row ", i + 1, " is ", x(i, j),
                " (samples must be finite)");
  const double ratio = to_hz / from_hz;
  const auto out_rows = static_cast<Index>(std::llround(static_cast<double>(x.rows()) * ratio));
  if (x.rows() == 0 || x.cols() == 0 || out_rows == 0) return Matrix::Zero(out_rows, x.cols());
#ifdef PHM_HAVE_SAMPLERATE
  // Interleaved float frames, as libsamplerate takes them.
  const Index channels = x.cols();
  std::vector<float> in(static_cast<std::size_t>(x.rows() * channels));
  for (Index i = 0; i < x.rows(); ++i)
    for (Index j = 0; j < channels; ++j) in[static_cast<std::size_t>(i * channels + j)] = static_cast<float>(x(i, j));
  // Room beyond round(N·ratio): the converter may produce a frame more than the rounded count.
  std::vector<float> out(static_cast<std::size_t>((out_rows + 16) * channels));
  SRC_DATA d{};
  d.data_in = in.data();
  d.data_out = out.data();
  d.input_frames = static_cast<long>(x.rows());
  d.output_frames = static_cast<long>(out_rows + 16);
  d.src_ratio = ratio;
  const int type = quality == ResampleQuality::sinc_best     ? SRC_SINC_BEST_QUALITY
                   : quality == ResampleQuality::sinc_medium ? SRC_SINC_MEDIUM_QUALITY
                                                             : SRC_SINC_FASTEST;
  if (const int e = src_simple(&d, type, static_cast<int>(channels)); e != 0)
    detail::raise<runtime_error>("phm::io::resample: libsamplerate: ", src_strerror(e));
  Matrix y = Matrix::Zero(out_rows, channels);
  const Index got = std::min<Index>(out_rows, static_cast<Index>(d.output_frames_gen));
  for (Index i = 0; i < got; ++i)
    for (Index j = 0; j < channels; ++j) y(i, j) = static_cast<double>(out[static_cast<std::size_t>(i * channels + j)]);
  return y;
#else
  (void)quality;
  detail::raise<runtime_error>("phm::io::resample: phm was built without libsamplerate (install the Debian package "
                               "libsamplerate0-dev and rebuild)");
#endif
}

Table resample_table(const Table& table, double from_hz, double to_hz, std::string_view time_column,
                     std::string_view where, ResampleQuality quality) {
  std::vector<std::string> names;
  for (std::size_t j = 0; j < table.cols(); ++j) {
    const std::string& n = table.names()[j];
    if (!time_column.empty() && n == time_column) continue;
    if (!table.is_numeric(j))
      detail::raise<invalid_argument>(where, ": column '", n, "' holds text (labels), which cannot be resampled; ",
                                      "resample the recording without it");
    names.push_back(n);
  }
  const Matrix y = resample(table.matrix(names), from_hz, to_hz, quality);
  Table out;
  for (std::size_t j = 0; j < table.cols(); ++j) {
    const std::string& n = table.names()[j];
    if (!time_column.empty() && n == time_column) {
      const double t0 = table.rows() > 0 ? table.column(n)[0] : 0.0;
      Vector t(y.rows());
      for (Index k = 0; k < y.rows(); ++k) t[k] = t0 + static_cast<double>(k) / to_hz;
      out.add_column(n, t);
    } else {
      const auto at = std::find(names.begin(), names.end(), n) - names.begin();
      out.add_column(n, y.col(static_cast<Index>(at)));
    }
  }
  return out;
}

}  // namespace phm::io
