// Features chosen by name, for one or several channels (phm/features/spectral.hpp).
#include <phm/features/spectral.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace phm::features {

namespace {

const char* const bearing_names[4] = {"ftf_energy", "bpfo_energy", "bpfi_energy", "bsf_energy"};

enum class Kind { time, centroid, spread, kurtosis, band, envelope_rms, envelope_peak, bearing };

/// One requested column: what it is and, for time/band/bearing, which one.
struct Slot {
  Kind kind;
  Index index = 0;
};

std::vector<std::string> time_names() {
  FeatureSet set;
  set.shape_statistics = true;
  return set.names();
}

std::vector<std::string> band_names(const std::vector<double>& edges) {
  if (edges.size() < 2) return {};
  FeatureSet set;
  set.spectral = true;
  set.sampling_rate = 1.0;
  set.band_edges = edges;
  std::vector<std::string> all = set.names();
  return {all.end() - static_cast<std::ptrdiff_t>(edges.size() - 1), all.end()};
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

Slot slot_of(const std::string& name, const SpectralOptions& o, const char* where) {
  const auto times = time_names();
  for (std::size_t j = 0; j < times.size(); ++j)
    if (times[j] == name) return {Kind::time, static_cast<Index>(j)};
  if (name == "spectral_centroid") return {Kind::centroid};
  if (name == "spectral_spread") return {Kind::spread};
  if (name == "spectral_kurtosis") return {Kind::kurtosis};
  if (name == "envelope_rms") return {Kind::envelope_rms};
  if (name == "envelope_peak_frequency") return {Kind::envelope_peak};
  const auto bands = band_names(o.band_edges);
  for (std::size_t j = 0; j < bands.size(); ++j)
    if (bands[j] == name) return {Kind::band, static_cast<Index>(j)};
  for (Index j = 0; j < 4; ++j)
    if (name == bearing_names[j]) {
      PHM_CHECK(o.bearing.has_value(), where, "feature '", name,
                "' needs a bearing geometry and shaft speed (SpectralOptions::bearing; --bearing and --shaft-hz "
                "in phm features)");
      return {Kind::bearing, j};
    }
  PHM_CHECK(name.rfind("band_power_", 0) != 0 || !bands.empty(), where, "feature '", name,
            "' needs band edges (SpectralOptions::band_edges; --bands in phm features)");
  detail::raise<invalid_argument>(where, ": unknown feature '", name, "'; the known features are: ",
                                  joined(known_feature_names(o)));
}

/// An analyser for one window length and the bin masks of its frequency grid.
struct Grid {
  SpectrumAnalyzer analyzer;
  std::vector<Index> band;                 ///< band of each bin, −1 outside every band
  std::vector<std::vector<char>> bearing;  ///< per bearing frequency: bin inside one of its bands
  Grid(Index length, const SpectralOptions& o) : analyzer(length, o.sampling_rate) {
    const Index bins = analyzer.bins();
    band.assign(static_cast<std::size_t>(bins), -1);
    const auto edges = o.band_edges;
    const auto nb = static_cast<Index>(edges.size()) - 1;
    for (Index k = 0; k < bins; ++k) {
      const double f = analyzer.frequency(k);
      for (Index j = 0; j < nb; ++j) {
        const double lo = edges[static_cast<std::size_t>(j)], hi = edges[static_cast<std::size_t>(j + 1)];
        if (f >= lo && (f < hi || (j == nb - 1 && f == hi))) {
          band[static_cast<std::size_t>(k)] = j;
          break;
        }
      }
    }
    if (!o.bearing) return;
    const BearingFrequencies bf = bearing_frequencies(*o.bearing, o.shaft_hz);
    const double centre[4] = {bf.ftf, bf.bpfo, bf.bpfi, bf.bsf};
    const double half = o.half_width_hz > 0.0 ? o.half_width_hz : o.sampling_rate / static_cast<double>(length);
    bearing.assign(4, std::vector<char>(static_cast<std::size_t>(bins), 0));
    for (std::size_t j = 0; j < 4; ++j)
      for (Index k = 0; k < bins; ++k)
        for (int h = 1; h <= o.harmonics; ++h)
          if (std::abs(analyzer.frequency(k) - h * centre[j]) <= half) bearing[j][static_cast<std::size_t>(k)] = 1;
  }
};

/// Spectral-shape statistics of one power spectrum (Peeters 2004 §6.1): centroid, spread, kurtosis.
void shape_of(const SpectrumAnalyzer& a, const double* p, double out[3]) {
  double total = 0.0, moment = 0.0;
  for (Index k = 0; k < a.bins(); ++k) {
    total += p[k];
    moment += a.frequency(k) * p[k];
  }
  out[0] = out[1] = out[2] = 0.0;
  if (!(total > 0.0)) return;
  const double c = moment / total;
  double m2 = 0.0, m4 = 0.0;
  for (Index k = 0; k < a.bins(); ++k) {
    const double d2 = (a.frequency(k) - c) * (a.frequency(k) - c);
    m2 += d2 * p[k];
    m4 += d2 * d2 * p[k];
  }
  m2 /= total;
  m4 /= total;
  out[0] = c;
  out[1] = std::sqrt(m2);
  out[2] = m2 > 0.0 ? m4 / (m2 * m2) : 0.0;
}

/// The non-time columns of window row `w`.
void spectral_row(Grid& g, const double* x, double mean, bool envelope, const std::vector<Slot>& slots,
                  std::vector<double>& power, std::vector<double>& env, Matrix& out, Index w) {
  const Index bins = g.analyzer.bins();
  power.resize(static_cast<std::size_t>(bins));
  env.resize(static_cast<std::size_t>(bins));
  double env_rms = 0.0;
  g.analyzer.spectra(x, mean, power.data(), envelope ? env.data() : nullptr, &env_rms);
  double shape[3];
  shape_of(g.analyzer, power.data(), shape);
  for (std::size_t c = 0; c < slots.size(); ++c) {
    const Slot s = slots[c];
    double v = 0.0;
    switch (s.kind) {
      case Kind::time: continue;
      case Kind::centroid: v = shape[0]; break;
      case Kind::spread: v = shape[1]; break;
      case Kind::kurtosis: v = shape[2]; break;
      case Kind::band:
        for (Index k = 0; k < bins; ++k)
          if (g.band[static_cast<std::size_t>(k)] == s.index) v += power[static_cast<std::size_t>(k)];
        break;
      case Kind::envelope_rms: v = env_rms; break;
      case Kind::envelope_peak: {
        Index best = 0;
        for (Index k = 1; k < bins; ++k)
          if (env[static_cast<std::size_t>(k)] > (best == 0 ? 0.0 : env[static_cast<std::size_t>(best)])) best = k;
        v = g.analyzer.frequency(best);
        break;
      }
      case Kind::bearing: {
        const auto& mask = g.bearing[static_cast<std::size_t>(s.index)];
        for (Index k = 0; k < bins; ++k)
          if (mask[static_cast<std::size_t>(k)]) v += env[static_cast<std::size_t>(k)];
        break;
      }
    }
    out(w, static_cast<Index>(c)) = v;
  }
}

}  // namespace

void SpectralOptions::validate(const char* where) const {
  PHM_CHECK(std::isfinite(sampling_rate) && sampling_rate > 0.0, where,
            "spectral features need a positive finite sampling_rate, got ", sampling_rate, " Hz");
  if (!band_edges.empty()) {
    FeatureSet set;
    set.spectral = true;
    set.sampling_rate = sampling_rate;
    set.band_edges = band_edges;
    set.validate(where);
  }
  if (bearing) {
    bearing->validate(where);
    PHM_CHECK(std::isfinite(shaft_hz) && shaft_hz > 0.0, where, "bearing energies need shaft_hz > 0, got ", shaft_hz);
  }
  PHM_CHECK(harmonics >= 1, where, "harmonics must be >= 1, got ", harmonics);
  PHM_CHECK(std::isfinite(half_width_hz) && half_width_hz >= 0.0, where, "half_width_hz must be >= 0, got ",
            half_width_hz);
}

std::vector<std::string> known_feature_names(const SpectralOptions& o) {
  std::vector<std::string> out = time_names();
  for (const char* n : {"spectral_centroid", "spectral_spread", "spectral_kurtosis"}) out.emplace_back(n);
  for (auto& b : band_names(o.band_edges)) out.push_back(std::move(b));
  out.emplace_back("envelope_rms");
  out.emplace_back("envelope_peak_frequency");
  if (o.bearing)
    for (const char* n : bearing_names) out.emplace_back(n);
  return out;
}

FeatureMatrix extract_named(const Eigen::Ref<const Vector>& signal, const WindowOptions& windows,
                            const std::vector<std::string>& names, const SpectralOptions& options) {
  constexpr const char* where = "phm::features::extract_named";
  PHM_CHECK(!names.empty(), where, "no feature names given");
  std::vector<Slot> slots;
  bool spectral = false, envelope = false;
  for (std::size_t c = 0; c < names.size(); ++c) {
    PHM_CHECK(std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(c), names[c]) ==
                  names.begin() + static_cast<std::ptrdiff_t>(c),
              where, "feature '", names[c], "' is asked for twice");
    slots.push_back(slot_of(names[c], options, where));
    spectral = spectral || slots.back().kind != Kind::time;
    envelope = envelope || slots.back().kind == Kind::envelope_rms || slots.back().kind == Kind::envelope_peak ||
               slots.back().kind == Kind::bearing;
  }
  if (spectral) options.validate(where);
  FeatureSet set;
  set.shape_statistics = true;
  const FeatureMatrix stats = extract(signal, windows, set);  // validates the signal and the windows
  FeatureMatrix fm;
  fm.names = names;
  fm.values.resize(stats.rows(), static_cast<Index>(names.size()));
  for (std::size_t c = 0; c < slots.size(); ++c)
    if (slots[c].kind == Kind::time) fm.values.col(static_cast<Index>(c)) = stats.values.col(slots[c].index);
  if (spectral) {
    std::map<Index, std::unique_ptr<Grid>> grids;  // one per window length (a kept tail has its own)
    std::vector<double> power, env;
    const Vector contiguous = signal;
    for (Index w = 0; w < stats.rows(); ++w) {
      const Index len = stats.lengths[static_cast<std::size_t>(w)];
      PHM_CHECK(len >= 2, where, "spectral features need windows of >= 2 samples, window ", w, " has ", len);
      auto& g = grids[len];
      if (!g) g = std::make_unique<Grid>(len, options);
      spectral_row(*g, contiguous.data() + stats.starts[static_cast<std::size_t>(w)], stats.values(w, 0), envelope,
                   slots, power, env, fm.values, w);
    }
  }
  fm.starts = stats.starts;
  fm.lengths = stats.lengths;
  return fm;
}

FeatureMatrix extract_channels(const Eigen::Ref<const Matrix>& signals, const std::vector<std::string>& channel_names,
                               const WindowOptions& windows, const std::vector<std::string>& names,
                               const SpectralOptions& options) {
  constexpr const char* where = "phm::features::extract_channels";
  PHM_CHECK(static_cast<Index>(channel_names.size()) == signals.cols(), where, "got ", channel_names.size(),
            " channel names for ", signals.cols(), " channels");
  PHM_CHECK(signals.cols() > 0, where, "no channels");
  FeatureMatrix out;
  const auto d = static_cast<Index>(names.size());
  for (Index c = 0; c < signals.cols(); ++c) {
    const std::string& ch = channel_names[static_cast<std::size_t>(c)];
    FeatureMatrix one;
    try {
      // A contiguous copy: the window sums (SIMD reductions) then depend on where a window lies in
      // its channel only, not on the other channels' lengths.
      const Vector channel = signals.col(c);
      one = extract_named(channel, windows, names, options);
    } catch (const invalid_argument& e) {
      if (signals.cols() == 1) throw;
      detail::raise<invalid_argument>(e.what(), " (channel '", ch, "')");
    }
    if (c == 0) {
      out.values.resize(one.rows(), d * signals.cols());
      out.starts = one.starts;
      out.lengths = one.lengths;
    }
    out.values.middleCols(c * d, d) = one.values;
    for (const auto& n : names) out.names.push_back(ch + "_" + n);
  }
  return out;
}

}  // namespace phm::features
