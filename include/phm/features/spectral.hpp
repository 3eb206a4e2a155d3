// phm::features — spectral, envelope and bearing features of windows, chosen by name, for one or
// several channels in one call (docs/features.md, "Spectral, envelope and bearing features").
#ifndef PHM_FEATURES_SPECTRAL_HPP
#define PHM_FEATURES_SPECTRAL_HPP

#include <phm/core.hpp>
#include <phm/features/time_domain.hpp>
#include <phm/features/windowing.hpp>

#include <complex>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace phm::features {

/// Rolling-element bearing geometry (lengths in any one unit; only the ratio d/D matters).
struct BearingGeometry {
  int balls = 0;                 ///< number of rolling elements n (> 0)
  double ball_diameter = 0.0;    ///< rolling-element diameter d (> 0)
  double pitch_diameter = 0.0;   ///< pitch diameter D (> d)
  double contact_angle_deg = 0;  ///< contact angle φ [degrees], 0 for a deep-groove ball bearing, in [0, 90)

  /// @throws phm::invalid_argument naming `where` and the bad field.
  void validate(const char* where) const;
};

/// Characteristic fault frequencies of a bearing [Hz].
struct BearingFrequencies {
  double ftf = 0.0;   ///< fundamental train (cage) frequency
  double bpfo = 0.0;  ///< ball pass frequency, outer race
  double bpfi = 0.0;  ///< ball pass frequency, inner race
  double bsf = 0.0;   ///< ball spin frequency
};

/**
 * @brief Kinematic fault frequencies of a bearing whose inner race turns at `shaft_hz` and whose
 * outer race is fixed (Harris & Kotzalas, Rolling Bearing Analysis, 5th ed., §6; Randall & Antoni,
 * "Rolling element bearing diagnostics — A tutorial", MSSP 25 (2011), eq. 1–4). With r = (d/D) cos φ:
 *   FTF = f_r/2 (1 − r),  BPFO = n f_r/2 (1 − r),  BPFI = n f_r/2 (1 + r),
 *   BSF = D/(2d) f_r (1 − r²)   (the spin frequency of one element; a spall on it hits at 2·BSF).
 * @throws phm::invalid_argument for an invalid geometry or a non-positive or non-finite shaft speed.
 */
[[nodiscard]] BearingFrequencies bearing_frequencies(const BearingGeometry& geometry, double shaft_hz);

/**
 * @brief FFT transforms of windows of one fixed length, with the FFTW plans made once and reused
 * for every window (the planner runs under the process-wide FFTW mutex; executing is lock-free).
 * Not thread-safe: use one analyser per thread.
 *
 * With X_k = Σ_n x_n e^{−2πi kn/L} (FFTW's unnormalised forward DFT) and f_k = k fs / L:
 * - power_spectrum(): P_k = c_k |X_k|² / L² of the mean-removed window, k = 0..⌊L/2⌋, c_k = 2 except
 *   at DC and Nyquist (c = 1), so Σ P_k = population variance (Parseval);
 * - analytic_signal(): z = x + i H[x], computed as the inverse DFT of X_k h_k with h_0 = 1,
 *   h_k = 2 for 0 < k < L/2, h_{L/2} = 1 (L even), h_k = 0 above (Marple, "Computing the discrete-time
 *   analytic signal via FFT", IEEE Trans. SP 47 (1999) — the algorithm of scipy.signal.hilbert);
 * - envelope(): |z| of the raw window; envelope_spectrum(): P_k of the envelope of the mean-removed
 *   window (the envelope's own mean removed too), the squared-envelope-free "envelope spectrum" of
 *   Randall & Antoni (2011) §3.
 */
class SpectrumAnalyzer {
 public:
  /// @throws phm::invalid_argument if length < 2 or fs is not positive and finite.
  SpectrumAnalyzer(Index length, double sampling_rate);
  ~SpectrumAnalyzer();
  SpectrumAnalyzer(SpectrumAnalyzer&&) noexcept;
  SpectrumAnalyzer& operator=(SpectrumAnalyzer&&) noexcept;
  SpectrumAnalyzer(const SpectrumAnalyzer&) = delete;
  SpectrumAnalyzer& operator=(const SpectrumAnalyzer&) = delete;

  [[nodiscard]] Index length() const noexcept;
  [[nodiscard]] Index bins() const noexcept;  ///< ⌊L/2⌋ + 1
  [[nodiscard]] double sampling_rate() const noexcept;
  [[nodiscard]] double frequency(Index k) const noexcept;  ///< k fs / L [Hz]

  /// One-sided power spectrum of the mean-removed window (bins() values). @pre x has length() samples.
  [[nodiscard]] Vector power_spectrum(const Eigen::Ref<const Vector>& x);
  /// Discrete analytic signal of x (length() values), equal to scipy.signal.hilbert(x).
  [[nodiscard]] Eigen::VectorXcd analytic_signal(const Eigen::Ref<const Vector>& x);
  /// |analytic_signal(x)|.
  [[nodiscard]] Vector envelope(const Eigen::Ref<const Vector>& x);
  /// One-sided power spectrum of the envelope of x − mean(x), the envelope's mean removed (bins() values).
  [[nodiscard]] Vector envelope_spectrum(const Eigen::Ref<const Vector>& x);

  /**
   * @brief The transforms behind the calls above on caller-owned arrays, without allocating:
   * `power` (bins() values) receives the power spectrum of x − mean; if `envelope_power` is not
   * null it receives the envelope spectrum and `*envelope_rms` the rms of the envelope of x − mean.
   * @pre x has length() samples; `mean` is their mean (passed in because callers have it).
   */
  void spectra(const double* x, double mean, double* power, double* envelope_power, double* envelope_rms);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/**
 * @brief What the named spectral features need: the sampling rate, band edges for the
 * `band_power_<lo>_<hi>_hz` columns, and a bearing with its shaft speed for the
 * `<ftf|bpfo|bpfi|bsf>_energy` columns.
 */
struct SpectralOptions {
  double sampling_rate = 0.0;       ///< fs [Hz] (> 0)
  std::vector<double> band_edges;   ///< increasing edges [Hz]; empty: no band_power_* features
  std::optional<BearingGeometry> bearing;  ///< geometry for the bearing energies
  double shaft_hz = 0.0;            ///< shaft (inner-race) speed [Hz] for the bearing energies
  int harmonics = 3;                ///< bearing energies sum bands around h·f for h = 1..harmonics
  /// Half width of each bearing band [Hz]; 0: one bin spacing fs/L (a band of 2–3 bins).
  double half_width_hz = 0.0;

  /// @throws phm::invalid_argument naming `where` for an invalid rate, edges, bearing or band shape.
  void validate(const char* where) const;
};

/**
 * @brief Every feature name that extract_named() accepts under `options`, in catalogue order:
 * the paper's eight and the five shape statistics (time_domain.hpp), `spectral_centroid`,
 * `spectral_spread`, `spectral_kurtosis`, the band powers (if band edges are set),
 * `envelope_rms`, `envelope_peak_frequency`, and the four bearing energies (if a bearing is set).
 */
[[nodiscard]] std::vector<std::string> known_feature_names(const SpectralOptions& options);

/**
 * @brief The features `names` (any order, each at most once) of each window of `signal`.
 *
 * Definitions, for a window with power spectrum P_k at f_k (SpectrumAnalyzer) and S = Σ_k P_k:
 * - spectral_centroid c = Σ f_k P_k / S [Hz]; spectral_spread s = sqrt(Σ (f_k − c)² P_k / S) [Hz];
 *   spectral_kurtosis = Σ (f_k − c)⁴ P_k / (S s⁴) (the spectral-shape statistics of Peeters,
 *   "A large set of audio features", CUIDADO report 2004, §6.1 — not Antoni's frequency-dependent
 *   spectral kurtosis); all 0 for a constant window (S = 0);
 * - band_power_<lo>_<hi>_hz = Σ P_k over lo ≤ f_k < hi (the last band also takes f_k = hi), as in
 *   FeatureSet; the time-domain features are those of extract();
 * - envelope e = |analytic signal of x − mean|: envelope_rms = sqrt(mean e²) (= sqrt(2)·rms of a
 *   mean-free window up to end effects), envelope_peak_frequency = f_k of the largest envelope-spectrum
 *   bin with k ≥ 1 [Hz] (0 if the envelope spectrum is zero);
 * - `<x>_energy` for x in ftf, bpfo, bpfi, bsf = Σ E_k of the envelope spectrum E over the bins with
 *   |f_k − h f_x| ≤ half width for some h = 1..harmonics (each bin counted once) [signal unit²].
 *
 * Cost: three FFTs of length L per window when a spectral, envelope or bearing feature is asked
 * for (one when only spectral features are), with plans reused across windows.
 * @throws phm::invalid_argument as extract(), for invalid options, an empty `names`, a repeated
 *         name, or an unknown name (the message lists the known names, or says which option a
 *         band or bearing feature needs).
 */
[[nodiscard]] FeatureMatrix extract_named(const Eigen::Ref<const Vector>& signal, const WindowOptions& windows,
                                          const std::vector<std::string>& names, const SpectralOptions& options);

/**
 * @brief extract_named() on every column of `signals` (samples × channels) in one call: the
 * columns are `<channel>_<feature>` for each channel, then each feature, channel-major. All
 * channels share the window layout. @throws phm::invalid_argument as extract_named(), or if
 * `channel_names` does not have one name per column.
 */
[[nodiscard]] FeatureMatrix extract_channels(const Eigen::Ref<const Matrix>& signals,
                                             const std::vector<std::string>& channel_names,
                                             const WindowOptions& windows, const std::vector<std::string>& names,
                                             const SpectralOptions& options);

}  // namespace phm::features

#endif  // PHM_FEATURES_SPECTRAL_HPP
