// phm::features time-domain and spectral features of windows (paper §4).
#include <phm/features/time_domain.hpp>

#include "../cwt/fftw.hpp"

#include <algorithm>
#include <mutex>
#include <new>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace phm::features {

namespace {

constexpr Index paper_count = 8;
constexpr Index shape_count = 5;

/// Edge value as it appears in a column name: shortest decimal text, '.' -> 'p' ("12.5" -> "12p5").
std::string edge_text(double v) {
  std::ostringstream os;
  os.precision(15);
  os << v;
  std::string s = os.str();
  std::replace(s.begin(), s.end(), '.', 'p');
  return s;
}

double safe_ratio(double num, double den) { return den > 0.0 ? num / den : 0.0; }

/// The paper's eight (and optionally the shape statistics) of x[0..L), written to out[0..).
void statistics(const double* x, Index length, bool shape, double* out) {
  const Eigen::Map<const Vector> w(x, length);
  const double n = static_cast<double>(length);
  const double sum = w.sum();
  const double mx = w.maxCoeff();
  const double mn = w.minCoeff();
  const double sum_sq = w.squaredNorm();
  const double mean = sum / n;
  // Second pass on the deviations with the compensating term (Chan, Golub & LeVeque 1983):
  // var = (Σd² − (Σd)²/n) / n removes the rounding error of the computed mean to first order.
  const auto d = w.array() - mean;
  const double sd = d.sum();
  const double sdd = d.square().sum();
  const double var = std::max(0.0, (sdd - sd * sd / n) / n);
  const double rms = std::sqrt(sum_sq / n);
  const double peak = std::max(std::abs(mx), std::abs(mn));
  out[0] = mean;
  out[1] = rms;
  out[2] = std::sqrt(var);
  out[3] = var;
  out[4] = mx - mn;
  out[5] = mx;
  out[6] = mn;
  out[7] = safe_ratio(peak, rms);
  if (!shape) return;
  // Zero spread up to rounding: skewness and kurtosis are 0, not ratios of rounding errors.
  const double tiny = 64.0 * std::numeric_limits<double>::epsilon() * peak;
  double skew = 0.0;
  double kurt = 0.0;
  if (var > tiny * tiny && var > 0.0) {
    const double m3 = (d * d.square()).sum() / n;
    const double m4 = d.square().square().sum() / n;
    skew = m3 / (var * std::sqrt(var));
    kurt = m4 / (var * var);
  }
  const double abs_mean = w.array().abs().sum() / n;
  const double sqrt_abs_mean = w.array().abs().sqrt().sum() / n;
  out[8] = skew;
  out[9] = kurt;
  out[10] = safe_ratio(rms, abs_mean);
  out[11] = safe_ratio(peak, abs_mean);
  out[12] = safe_ratio(peak, sqrt_abs_mean * sqrt_abs_mean);
}

/// Weight of DFT bin k in the one-sided power spectrum of a length-L window (Parseval).
double bin_weight(Index k, Index length) {
  return (k == 0 || 2 * k == length) ? 1.0 : 2.0;
}

/// Band index of bin frequency f, or -1 if outside every band.
Index band_of(double f, const std::vector<double>& edges) {
  const auto bands = static_cast<Index>(edges.size()) - 1;
  for (Index j = 0; j < bands; ++j) {
    const double lo = edges[static_cast<std::size_t>(j)];
    const double hi = edges[static_cast<std::size_t>(j + 1)];
    if (f >= lo && (f < hi || (j == bands - 1 && f == hi))) return j;
  }
  return -1;
}

/**
 * Spectral features of `count` windows of equal `length` whose mean-removed samples are the columns
 * of `centered` (length × count). Writes centroid then band powers to out.row(k).segment(col0, ...).
 * One batched FFTW real-to-complex transform of all the columns (fftw_plan_many_dft_r2c, the
 * unnormalised DFT X_k = Σ_i x_i e^{-2πi k i / L}), so the cost is O(L log L) per window.
 */
void spectral(const Matrix& centered, const FeatureSet& set, Matrix& out, Index row0, Index col0) {
  const Index length = centered.rows();
  const Index count = centered.cols();
  const Index bins = length / 2 + 1;
  const Index bands = static_cast<Index>(set.band_edges.size()) - 1;
  const double l2 = static_cast<double>(length) * static_cast<double>(length);
  struct Buffers {
    double* in;
    fftw_complex* spectrum;
    ~Buffers() {
      fftw_free(in);
      fftw_free(spectrum);
    }
  } buf{static_cast<double*>(fftw_malloc(sizeof(double) * static_cast<std::size_t>(length * count))),
        static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * static_cast<std::size_t>(bins * count)))};
  if (buf.in == nullptr || buf.spectrum == nullptr) throw std::bad_alloc();
  fftw_plan plan = nullptr;
  {
    const int n = static_cast<int>(length);
    std::lock_guard<std::mutex> lock(cwt::detail::fftw_planner_mutex());  // the planner is not thread-safe
    plan = fftw_plan_many_dft_r2c(1, &n, static_cast<int>(count), buf.in, nullptr, 1, n, buf.spectrum, nullptr, 1,
                                  static_cast<int>(bins), FFTW_ESTIMATE);
  }
  if (plan == nullptr) throw runtime_error("phm::features: FFTW could not plan a transform of length " +
                                           std::to_string(length));
  std::copy(centered.data(), centered.data() + length * count, buf.in);
  fftw_execute(plan);
  {
    std::lock_guard<std::mutex> lock(cwt::detail::fftw_planner_mutex());
    fftw_destroy_plan(plan);
  }
  std::vector<double> weight(static_cast<std::size_t>(bins)), freq(static_cast<std::size_t>(bins));
  std::vector<Index> band(static_cast<std::size_t>(bins));
  for (Index k = 0; k < bins; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    freq[ku] = static_cast<double>(k) * set.sampling_rate / static_cast<double>(length);
    weight[ku] = bin_weight(k, length) / l2;
    band[ku] = band_of(freq[ku], set.band_edges);
  }
  for (Index w = 0; w < count; ++w) {
    const fftw_complex* x = buf.spectrum + w * bins;
    double total = 0, moment = 0;
    auto powers = out.row(row0 + w).segment(col0 + 1, bands);
    powers.setZero();
    for (Index k = 0; k < bins; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const double p = weight[ku] * (x[k][0] * x[k][0] + x[k][1] * x[k][1]);
      total += p;
      moment += freq[ku] * p;
      if (band[ku] >= 0) powers[band[ku]] += p;
    }
    out(row0 + w, col0) = safe_ratio(moment, total);
  }
}

}  // namespace

const std::vector<std::string>& paper_feature_names() {
  static const std::vector<std::string> names = {"mean", "rms", "std", "var", "peak_to_peak", "max", "min",
                                                 "crest_factor"};
  return names;
}

FeatureSet FeatureSet::extended(double fs) {
  FeatureSet set;
  set.shape_statistics = true;
  set.spectral = true;
  set.sampling_rate = fs;
  const double nyquist = fs / 2.0;
  if (std::isfinite(fs) && fs > 0.0 && set.band_edges.back() > nyquist) {
    // Octave bands ending at the Nyquist frequency, at most six of them.
    std::vector<double> edges = {nyquist};
    while (edges.size() < 6 && edges.back() / 2.0 > 0.0) edges.push_back(edges.back() / 2.0);
    edges.push_back(0.0);
    std::reverse(edges.begin(), edges.end());
    set.band_edges = edges;
  }
  return set;
}

void FeatureSet::validate(const char* where) const {
  if (!spectral) return;
  PHM_CHECK(std::isfinite(sampling_rate) && sampling_rate > 0.0, where,
            "spectral features need a positive finite sampling_rate, got ", sampling_rate, " Hz");
  PHM_CHECK(band_edges.size() >= 2, where, "spectral features need at least two band edges, got ",
            band_edges.size());
  for (std::size_t j = 0; j < band_edges.size(); ++j) {
    PHM_CHECK(std::isfinite(band_edges[j]) && band_edges[j] >= 0.0, where, "band_edges[", j,
              "] must be a finite frequency >= 0 Hz, got ", band_edges[j]);
    PHM_CHECK(j == 0 || band_edges[j] > band_edges[j - 1], where, "band_edges must increase, but band_edges[", j,
              "] = ", band_edges[j], " <= band_edges[", j - 1, "] = ", band_edges[j - 1]);
  }
}

std::vector<std::string> FeatureSet::names() const {
  validate("phm::features::FeatureSet::names");
  std::vector<std::string> out = paper_feature_names();
  if (shape_statistics)
    for (const char* n : {"skewness", "kurtosis", "shape_factor", "impulse_factor", "clearance_factor"})
      out.emplace_back(n);
  if (spectral) {
    out.emplace_back("spectral_centroid");
    for (std::size_t j = 0; j + 1 < band_edges.size(); ++j)
      out.push_back("band_power_" + edge_text(band_edges[j]) + "_" + edge_text(band_edges[j + 1]) + "_hz");
  }
  return out;
}

Index FeatureSet::size() const {
  return paper_count + (shape_statistics ? shape_count : 0) +
         (spectral ? static_cast<Index>(band_edges.size()) : 0);  // centroid + (edges − 1) bands
}

Index FeatureMatrix::index_of(std::string_view name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return static_cast<Index>(j);
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  detail::raise<invalid_argument>("phm::features::FeatureMatrix::index_of: no feature named '", name,
                                  "'; the features are: ", all);
}

Vector FeatureMatrix::column(std::string_view name) const { return values.col(index_of(name)); }

FeatureMatrix extract(const Eigen::Ref<const Vector>& signal, const WindowOptions& options, const FeatureSet& set) {
  constexpr const char* where = "phm::features::extract";
  options.validate(where);
  set.validate(where);
  PHM_CHECK(signal.size() > 0, where, "the signal is empty");
  check_all_finite(signal, where, "signal");
  WindowLayout layout = window_layout(signal.size(), options);

  FeatureMatrix fm;
  fm.names = set.names();
  const Index count = layout.count();
  const Index dim = set.size();
  fm.values.resize(count, dim);
  // Rows are written one window at a time into a small row-major buffer, then scattered: the
  // output is column-major (N × D) and D is small.
  double row[paper_count + shape_count];
  for (Index k = 0; k < count; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    statistics(signal.data() + layout.starts[ku], layout.lengths[ku], set.shape_statistics, row);
    const Index stats = paper_count + (set.shape_statistics ? shape_count : 0);
    for (Index j = 0; j < stats; ++j) fm.values(k, j) = row[j];
  }
  if (set.spectral) {
    const Index col0 = paper_count + (set.shape_statistics ? shape_count : 0);
    const Index full = full_window_count(signal.size(), options);
    // Full windows, in chunks so that the centred copy stays small (≤ ~2 MB).
    const Index chunk = std::max<Index>(1, (Index{1} << 18) / options.length);
    for (Index w0 = 0; w0 < full; w0 += chunk) {
      const Index nw = std::min(chunk, full - w0);
      Matrix centered(options.length, nw);
      for (Index w = 0; w < nw; ++w) {
        const auto x = signal.segment(layout.starts[static_cast<std::size_t>(w0 + w)], options.length);
        centered.col(w) = x.array() - fm.values(w0 + w, 0);
      }
      spectral(centered, set, fm.values, w0, col0);
    }
    // A kept tail has its own length, hence its own frequency grid.
    for (Index k = full; k < count; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const Matrix centered = signal.segment(layout.starts[ku], layout.lengths[ku]).array() - fm.values(k, 0);
      spectral(centered, set, fm.values, k, col0);
    }
  }
  fm.starts = std::move(layout.starts);
  fm.lengths = std::move(layout.lengths);
  return fm;
}

Vector window_features(const Eigen::Ref<const Vector>& window, const FeatureSet& set) {
  constexpr const char* where = "phm::features::window_features";
  PHM_CHECK(window.size() > 0, where, "the window is empty");
  check_all_finite(window, where, "window");
  set.validate(where);
  WindowOptions one;
  one.length = window.size();
  one.hop = window.size();
  const FeatureMatrix fm = extract(window, one, set);
  return fm.values.row(0).transpose();
}

}  // namespace phm::features
