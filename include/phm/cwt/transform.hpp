// phm::cwt::Cwt — an FFTW-based continuous wavelet transform, planned once and reused.
//
// Algorithm (Torrence & Compo 1998 §3a, Eq. 4): the signal of N samples is extended to an
// efficient FFT length M (padding), transformed once by a real-to-complex FFT X_k, and for
// every scale s the product X_k·ψ̂*(s ω_k) (ω_k = 2π k f_s / M) is inverse-transformed:
//
//     W(s, n) = (1/M) Σ_k X_k · c(s) · ψ̂*(s ω_k) · e^{2πi k (n + p)/M}
//
// with c(s) = 1 (L1) or (2π s f_s)^{1/2} (L2, TC98 Eq. 6) and p the left padding. For the
// analytic wavelets only 0 < ω_k ≤ π f_s contribute (DC bin zero, Nyquist bin halved); for
// the real DOG the negative frequencies are filled by Hermitian symmetry. Bins where
// |ψ̂| < band_tolerance·max|ψ̂| are skipped (they cannot change a double result).
//
// The FFTW plans are made in the constructor (the planner is guarded by a global mutex,
// being the one part of FFTW that is not thread-safe); execution only uses new-array
// execute calls on buffers owned by the call, so a const Cwt may be used from any number
// of threads at once. FFTW types never appear here (pimpl).
#ifndef PHM_CWT_TRANSFORM_HPP
#define PHM_CWT_TRANSFORM_HPP

#include <phm/core.hpp>
#include <phm/cwt/scales.hpp>
#include <phm/cwt/wavelet.hpp>

#include <atomic>
#include <complex>
#include <memory>
#include <vector>

namespace phm::cwt {

/// How the signal is extended before the FFT.
enum class Padding {
  zero,       ///< zeros on both sides
  reflect,    ///< mirror without repeating the edge sample: d c b | a b c d | c b a (numpy 'reflect')
  symmetric,  ///< mirror repeating the edge sample: b a | a b c d | d c (MATLAB 'reflection')
  periodic,   ///< no extension, FFT length = N: the signal is taken as one period
};

/// FFTW planner rigour. `measure` times candidate algorithms once at construction.
enum class PlannerEffort { estimate, measure };

/// Options of the transform; the defaults are the reference scenario's (§6 of the paper leaves them open).
struct CwtOptions {
  double sampling_rate = 1000.0;             ///< f_s [Hz] (reference scenario: 1 kHz)
  Wavelet wavelet = Wavelet::morlet(6.0);    ///< reference scenario: analytic Morlet, ω0 = 6
  Normalization normalization = Normalization::l1;  ///< reference scenario: L1
  Padding padding = Padding::reflect;        ///< our choice (MATLAB-like); zero = TC98
  /// Padding on each side, in e-folding times (Wavelet::coi_factor·s) of the largest scale;
  /// ignored for periodic. 4 makes the Morlet kernel fall to e^{-16} ≈ 1e-7 at the far end.
  double pad_efolding_times = 4.0;
  bool remove_mean = false;                  ///< subtract the signal mean before padding (TC98)
  double band_tolerance = 1e-13;             ///< skip bins with |ψ̂| below this fraction of the peak
  /// Multi-rate frames: a scale's product is inverse-transformed at length M/D where D is the
  /// largest power of two dividing M with M/D >= multirate_oversampling × (bins where
  /// |ψ̂| >= 1e-4·peak). Larger = more accurate and slower (see docs/cwt.md for the error).
  /// Real wavelets (DOG) are always evaluated at full rate.
  double multirate_oversampling = 3.0;
  /// The FFT length M is made a multiple of this power of two (1 = any efficient length). Blocked
  /// frames set it to the largest multirate_decimation() of their scales, so that every block,
  /// whatever its length, evaluates each scale at the same factor D (docs/io.md, "Streaming").
  Index fft_length_multiple = 1;
  Index threads = 1;                         ///< threads over scales; 0 = hardware concurrency
  PlannerEffort planner = PlannerEffort::estimate;
};

/// A full-resolution transform of one signal: N × S (one row per time sample, one column per scale).
template <class Scalar = double>
struct Scalogram {
  MatrixX<std::complex<Scalar>> coefficients;  ///< W(s_j, t_n) at row n, column j
  Vector scales;       ///< s_j [s]
  Vector frequencies;  ///< peak frequency of s_j [Hz]
  /// Cone of influence per sample: the largest scale [s] not affected by the edges,
  /// coi_n = min(n, N−1−n) / (f_s · coi_factor) (TC98 §3g; +inf for periodic padding).
  Vector coi;

  /// |W| as sqrt(re² + im²) (the same arithmetic as Cwt::magnitude, so the two agree bit for bit).
  [[nodiscard]] MatrixX<Scalar> magnitude() const { return coefficients.cwiseAbs2().cwiseSqrt(); }
  [[nodiscard]] MatrixX<Scalar> power() const { return coefficients.cwiseAbs2(); }
  /// True when coefficient (n, j) lies inside the cone of influence (edge-affected).
  [[nodiscard]] bool in_coi(Index n, Index j) const { return scales[j] > coi[n]; }
};

/// Per-window pooling of log(1 + |W|), what the CWT–LSTM consumes.
struct FrameOptions {
  Index window_length = 100;  ///< samples per window (reference scenario: 100 = 0.1 s at 1 kHz)
  Index hop = 100;            ///< samples between window starts (reference scenario: 100)
  /// Multi-rate evaluation (see CwtOptions::multirate_oversampling); false = full resolution.
  bool multirate = true;
};

/// Frames: row w = window starting at sample window_start[w], column j = scale s_j:
/// values(w, j) = (1/L) Σ_{n in window} log(1 + |W(s_j, n)|).
template <class Scalar = double>
struct Frames {
  MatrixX<Scalar> values;
  Vector scales;       ///< [s]
  Vector frequencies;  ///< [Hz]
  Eigen::Matrix<Index, Eigen::Dynamic, 1> window_start;  ///< first sample of each window
};

/// The transform, built once for a signal length and a scale set, reused for any number of
/// signals. Scalar = double or float (explicitly instantiated in the library).
template <class Scalar = double>
class Cwt {
 public:
  /// @param signal_length N >= 1 samples
  /// @param scales        S >= 1 positive, finite scales [s]
  /// @throws phm::invalid_argument on bad arguments; phm::runtime_error if FFTW cannot plan.
  Cwt(Index signal_length, const Eigen::Ref<const Vector>& scales, const CwtOptions& options = {});
  /// Scales from `voices` per octave between fmin and fmax [Hz] (scales_from_frequency_range).
  [[nodiscard]] static Cwt from_frequency_range(Index signal_length, double fmin, double fmax, double voices,
                                                const CwtOptions& options = {});
  /// The transform of the same scales and options for signals of `signal_length` samples (same
  /// padding p). When its FFT length M comes out equal to this one's, the per-scale filters, the
  /// FFTW plans and the work arrays are shared, not rebuilt: the blocks of a stream
  /// (`phm cwt --frames`) differ in length but mostly share M. Results are bit-identical to a
  /// transform constructed for that length. Either transform may be destroyed first.
  [[nodiscard]] Cwt for_length(Index signal_length) const;
  ~Cwt();
  Cwt(Cwt&&) noexcept;
  Cwt& operator=(Cwt&&) noexcept;
  Cwt(const Cwt&) = delete;
  Cwt& operator=(const Cwt&) = delete;

  [[nodiscard]] Index signal_length() const noexcept;
  [[nodiscard]] Index scale_count() const noexcept;
  /// Padded FFT length M.
  [[nodiscard]] Index fft_length() const noexcept;
  /// Samples of padding before the signal.
  [[nodiscard]] Index pad_left() const noexcept;
  [[nodiscard]] const Vector& scales() const noexcept;
  [[nodiscard]] const Vector& frequencies() const noexcept;
  /// Fourier periods λ·s_j [s] (TC98 Table 1).
  [[nodiscard]] Vector fourier_periods() const;
  /// Cone of influence per sample as a scale [s] (see Scalogram::coi); computed on first use.
  [[nodiscard]] const Vector& coi() const;
  /// Inverse-FFT length used for scale j by the multi-rate frames (M / decimation).
  [[nodiscard]] Index multirate_length(Index j) const;
  [[nodiscard]] const CwtOptions& options() const noexcept;

  /// Complex coefficients of one signal (N samples, finite).
  [[nodiscard]] Scalogram<Scalar> transform(const Eigen::Ref<const VectorX<Scalar>>& signal) const;
  /// Same as transform(), into `result`, reusing its storage when the sizes already match
  /// (no allocation and no page faults for repeated transforms of equal-length signals).
  void transform_into(const Eigen::Ref<const VectorX<Scalar>>& signal, Scalogram<Scalar>& result) const;
  /// |W| (N × S) without keeping the complex coefficients.
  [[nodiscard]] MatrixX<Scalar> magnitude(const Eigen::Ref<const VectorX<Scalar>>& signal) const;
  /// One transform per column of `signals` (N × B).
  [[nodiscard]] std::vector<Scalogram<Scalar>> transform_batch(const Eigen::Ref<const MatrixX<Scalar>>& signals) const;
  /// Pooled frames of the transform of the whole signal (windows aligned to sample 0;
  /// ⌊(N − L)/hop⌋ + 1 windows). Requires window_length <= N, window_length >= 1, hop >= 1.
  [[nodiscard]] Frames<Scalar> frames(const Eigen::Ref<const VectorX<Scalar>>& signal,
                                      const FrameOptions& options = {}) const;

 private:
  struct Impl;
  explicit Cwt(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

extern template class Cwt<double>;
extern template class Cwt<float>;

namespace detail {
/// Test hooks: cwt_use_avx2 = false makes the frames' log(1 + |W|) take its portable (baseline
/// x86-64 / any CPU) path instead of the AVX-512F or AVX2 one chosen at run time; cwt_use_avx512 =
/// false stops at AVX2. All paths give identical bytes (tests/cwt).
extern std::atomic<bool> cwt_use_avx2;
extern std::atomic<bool> cwt_use_avx512;
}  // namespace detail

/// The multi-rate factor D that scale `scale` [s] gets when the FFT length allows it (a multiple
/// of D): the largest power of two with D·oversampling·w <= 1, where w is the width in cycles
/// per sample of the band where |ψ̂| >= 1e-4·peak (clipped at Nyquist), so that the decimated
/// rate M/D keeps `multirate_oversampling` samples per significant bin. 1 for real wavelets (DOG)
/// and when the band is wider than half the rate. Independent of the FFT length, so equal for
/// every block of a blocked transform.
[[nodiscard]] Index multirate_decimation(double scale, const CwtOptions& options);

/// Smallest length >= n of the form m·2^k with m in {8, 9, 10, 12, 14, 15} (or n itself when
/// n < 8): fast for FFTW and divisible by a large power of two (for the multi-rate frames).
[[nodiscard]] Index efficient_fft_length(Index n);

}  // namespace phm::cwt

#endif  // PHM_CWT_TRANSFORM_HPP
