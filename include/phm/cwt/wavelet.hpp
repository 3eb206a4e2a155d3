// Mother wavelets of phm::cwt, evaluated in closed form in the frequency domain.
//
// Every wavelet is described by its Fourier transform ψ̂(u) of the dimensionless argument
// u = s·ω (scale s in seconds times angular frequency ω in rad/s). Two normalizations are
// offered (see Normalization); the scale/frequency relations below are exact, not the
// FFT-peak estimate of PyWavelets' scale2frequency.
#ifndef PHM_CWT_WAVELET_HPP
#define PHM_CWT_WAVELET_HPP

#include <phm/core.hpp>

#include <cmath>
#include <complex>
#include <concepts>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>

namespace phm::cwt {

/// The wavelet families implemented.
enum class WaveletFamily {
  morlet,  ///< analytic Morlet (Gabor), parameter ω0 (Torrence & Compo 1998, Table 1)
  morse,   ///< generalized Morse, parameters γ and β (Lilly & Olhede 2009; MATLAB `cwt` default)
  paul,    ///< Paul of order m (Torrence & Compo 1998, Table 1); analytic
  dog,     ///< m-th derivative of a Gaussian (real-valued; m = 2 is the Mexican hat)
  custom,  ///< a user-defined type satisfying MotherWavelet
};

/// How the daughter wavelets are scaled.
enum class Normalization {
  /// Amplitude (L1-type) normalization, the default: ψ̂ is scaled so that max|ψ̂| = 2 for an
  /// analytic wavelet (1 for a real one), and W(s,b) = IFFT[X(ω)·ψ̂*(sω)](b). A tone
  /// A·cos(2πft) then gives |W| = A at the scale whose peak frequency is f (MATLAB `cwt`).
  l1,
  /// Energy (L2) normalization of Torrence & Compo 1998: ∫|ψ̂0(u)|² du = 1 and
  /// W(s,b) = IFFT[X(ω)·(2π s/δt)^{1/2}·ψ̂0*(sω)](b) (TC98 Eq. 4 with Eq. 6).
  l2,
};

/// Frequency interval [lo, hi] (dimensionless u = s·ω) outside which |ψ̂(u)| is below a tolerance.
struct WaveletBand {
  double lo;
  double hi;
};

/**
 * @brief What the transform needs of a mother wavelet: the extension point of phm::cwt.
 *
 * A type W is a mother wavelet when, for the dimensionless frequency u = s·ω:
 * - `w.fourier(u, norm)` is ψ̂(u) under `norm` (L1: max|ψ̂| = 2 for an analytic wavelet, 1 for a
 *   real one; L2: ∫|ψ̂|² du = 1, Torrence & Compo 1998 Eq. 8);
 * - `w.relative_magnitude(u)` is |ψ̂(u)| / max|ψ̂| in [0, 1];
 * - `w.peak_frequency()` is u_p = argmax|ψ̂|, `w.fourier_factor()` λ (Fourier period = λ·s) and
 *   `w.coi_factor()` the e-folding time of the cone of influence over the scale (TC98 Table 1);
 * - `w.band(tol)` is the smallest [lo, hi] outside which |ψ̂| < tol·max|ψ̂| (u ≥ 0);
 * - `w.analytic()` is true when ψ̂(u) = 0 for u ≤ 0, and `w.name()` a label.
 * The contract test tests/cwt/wavelet_contract_test.cpp checks these properties for every
 * implementation (Morlet, Morse, Paul, Dog, and the type-erased Wavelet); any W that satisfies the
 * concept converts to a Wavelet and so goes into CwtOptions::wavelet, see examples/extending/.
 */
template <class W>
concept MotherWavelet = std::copy_constructible<W> && requires(const W& w, double u, Normalization norm) {
  { w.name() } -> std::convertible_to<std::string>;
  { w.analytic() } -> std::convertible_to<bool>;
  { w.fourier(u, norm) } -> std::convertible_to<std::complex<double>>;
  { w.relative_magnitude(u) } -> std::convertible_to<double>;
  { w.peak_frequency() } -> std::convertible_to<double>;
  { w.fourier_factor() } -> std::convertible_to<double>;
  { w.coi_factor() } -> std::convertible_to<double>;
  { w.band(u) } -> std::convertible_to<WaveletBand>;
};

/**
 * @brief The band of a wavelet whose log relative magnitude ln(|ψ̂(u)|/max|ψ̂|) is unimodal on
 *        u > 0 with its maximum 0 at `peak`: bisection on each side of the peak (200 halvings).
 * Shared by the built-in wavelets and available to user-defined ones.
 * @throws phm::invalid_argument unless 0 < tolerance < 1.
 */
[[nodiscard]] WaveletBand unimodal_band(const std::function<double(double)>& log_relative, double peak,
                                        double tolerance);

/// Analytic Morlet: ψ̂0(u) = π^{-1/4} e^{-(u-ω0)²/2} H(u) (TC98 Table 1). Requires ω0 > 0.
class Morlet {
 public:
  explicit Morlet(double omega0 = 6.0);
  [[nodiscard]] double omega0() const noexcept { return omega0_; }
  [[nodiscard]] std::string name() const;
  [[nodiscard]] bool analytic() const noexcept { return true; }
  [[nodiscard]] std::complex<double> fourier(double u, Normalization norm = Normalization::l1) const;
  [[nodiscard]] double relative_magnitude(double u) const;
  [[nodiscard]] double log_relative(double u) const { return -0.5 * (u - omega0_) * (u - omega0_); }
  [[nodiscard]] double peak_frequency() const noexcept { return omega0_; }
  [[nodiscard]] double fourier_factor() const;
  [[nodiscard]] double coi_factor() const;
  [[nodiscard]] WaveletBand band(double tolerance) const;

 private:
  double omega0_;
};

/// Generalized Morse: ψ̂(u) ∝ u^β e^{-u^γ} H(u); γ > 0, β > 0 (Lilly & Olhede 2009). MATLAB's
/// default is γ=3, β=20 (time-bandwidth product P² = βγ = 60).
class Morse {
 public:
  explicit Morse(double gamma = 3.0, double beta = 20.0);
  [[nodiscard]] double gamma() const noexcept { return gamma_; }
  [[nodiscard]] double beta() const noexcept { return beta_; }
  [[nodiscard]] std::string name() const;
  [[nodiscard]] bool analytic() const noexcept { return true; }
  [[nodiscard]] std::complex<double> fourier(double u, Normalization norm = Normalization::l1) const;
  [[nodiscard]] double relative_magnitude(double u) const;
  [[nodiscard]] double log_relative(double u) const;
  [[nodiscard]] double peak_frequency() const noexcept { return peak_; }
  [[nodiscard]] double fourier_factor() const;
  [[nodiscard]] double coi_factor() const;
  [[nodiscard]] WaveletBand band(double tolerance) const;

 private:
  double gamma_;
  double beta_;
  double peak_;     // u_p = (β/γ)^{1/γ}
  double l2_peak_;  // max|ψ̂0| under L2
};

/// Paul of order m ≥ 1: ψ̂0(u) = 2^m/√(m(2m−1)!) u^m e^{-u} H(u) (TC98 Table 1).
class Paul {
 public:
  explicit Paul(int m = 4);
  [[nodiscard]] int order() const noexcept { return static_cast<int>(m_); }
  [[nodiscard]] std::string name() const;
  [[nodiscard]] bool analytic() const noexcept { return true; }
  [[nodiscard]] std::complex<double> fourier(double u, Normalization norm = Normalization::l1) const;
  [[nodiscard]] double relative_magnitude(double u) const;
  [[nodiscard]] double log_relative(double u) const { return m_ * std::log(u / m_) - (u - m_); }
  [[nodiscard]] double peak_frequency() const noexcept { return m_; }
  [[nodiscard]] double fourier_factor() const;
  [[nodiscard]] double coi_factor() const;
  [[nodiscard]] WaveletBand band(double tolerance) const;

 private:
  double m_;
  double l2_peak_;
};

/// Derivative of Gaussian of order m ≥ 1: ψ̂0(u) = −(i^m/√Γ(m+½)) u^m e^{-u²/2} (TC98 Table 1);
/// real-valued, m = 2 is the Mexican hat (PyWavelets' `mexh`).
class Dog {
 public:
  explicit Dog(int m = 2);
  [[nodiscard]] int order() const noexcept { return static_cast<int>(m_); }
  [[nodiscard]] std::string name() const;
  [[nodiscard]] bool analytic() const noexcept { return false; }
  [[nodiscard]] std::complex<double> fourier(double u, Normalization norm = Normalization::l1) const;
  [[nodiscard]] double relative_magnitude(double u) const;
  [[nodiscard]] double log_relative(double u) const { return m_ * std::log(u / peak_) - 0.5 * (u * u - m_); }
  [[nodiscard]] double peak_frequency() const noexcept { return peak_; }
  [[nodiscard]] double fourier_factor() const;
  [[nodiscard]] double coi_factor() const;
  [[nodiscard]] WaveletBand band(double tolerance) const;

 private:
  double m_;
  double peak_;
  double l2_peak_;
};

namespace detail {

/// The virtual interface one Wavelet holds; every call forwards to the wrapped MotherWavelet.
struct AnyWaveletBase {
  virtual ~AnyWaveletBase() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual bool analytic() const = 0;
  [[nodiscard]] virtual std::complex<double> fourier(double u, Normalization norm) const = 0;
  [[nodiscard]] virtual double relative_magnitude(double u) const = 0;
  [[nodiscard]] virtual double peak_frequency() const = 0;
  [[nodiscard]] virtual double fourier_factor() const = 0;
  [[nodiscard]] virtual double coi_factor() const = 0;
  [[nodiscard]] virtual WaveletBand band(double tolerance) const = 0;
};

}  // namespace detail

/**
 * @brief Any mother wavelet, by value: a built-in (Morlet, Morse, Paul, Dog) or a user type that
 *        satisfies MotherWavelet (converted implicitly). What CwtOptions holds, so the compiled
 *        transform accepts every wavelet without being a template on it. Cheap to copy (shared,
 *        immutable state).
 */
class Wavelet {
 public:
  /// Analytic Morlet (see Morlet). Requires ω0 > 0.
  [[nodiscard]] static Wavelet morlet(double omega0 = 6.0) { return Wavelet(Morlet(omega0)); }
  /// Generalized Morse (see Morse).
  [[nodiscard]] static Wavelet morse(double gamma = 3.0, double beta = 20.0) { return Wavelet(Morse(gamma, beta)); }
  /// Paul of order m ≥ 1 (see Paul).
  [[nodiscard]] static Wavelet paul(int m = 4) { return Wavelet(Paul(m)); }
  /// Derivative of Gaussian of order m ≥ 1 (see Dog).
  [[nodiscard]] static Wavelet dog(int m = 2) { return Wavelet(Dog(m)); }
  /// The Mexican hat, DOG of order 2 (identical to PyWavelets' `mexh`).
  [[nodiscard]] static Wavelet mexican_hat() { return dog(2); }
  /// Parse "morlet", "morlet:7", "morse", "morse:3,20", "paul", "paul:4", "dog", "dog:6", "mexh".
  /// @throws phm::invalid_argument on an unknown name or bad parameters.
  [[nodiscard]] static Wavelet parse(std::string_view text);

  /// The reference scenario's analytic Morlet, ω0 = 6 (defined in the library: GCC 12 flags the
  /// inlined shared_ptr of a value-initialised aggregate holding a Wavelet as maybe-uninitialised).
  Wavelet();
  /// Any mother wavelet (implicit, so `options.wavelet = MyWavelet{...}` works).
  template <class W>
    requires(!std::same_as<std::remove_cvref_t<W>, Wavelet> && MotherWavelet<W>)
  Wavelet(W wavelet);  // NOLINT(google-explicit-constructor)

  /// The built-in family, or WaveletFamily::custom for a user type.
  [[nodiscard]] WaveletFamily family() const noexcept { return family_; }
  /// First parameter: ω0 (Morlet), γ (Morse), m (Paul, DOG); 0 for a user type.
  [[nodiscard]] double first_parameter() const noexcept { return p1_; }
  /// Second parameter: β (Morse); 0 for the other families.
  [[nodiscard]] double second_parameter() const noexcept { return p2_; }
  /// True for the analytic families (Morlet, Morse, Paul): ψ̂(u) = 0 for u ≤ 0.
  [[nodiscard]] bool analytic() const { return self_->analytic(); }
  /// Canonical name; for the built-ins parseable by parse(): "morlet:6", "morse:3,20", "paul:4", "dog:2".
  [[nodiscard]] std::string name() const { return self_->name(); }

  /// ψ̂(u) under `norm` (for l2: ψ̂0 with ∫|ψ̂0|² du = 1; for l1: scaled to peak 2 (analytic)
  /// or 1 (real)). The (2π s/δt)^{1/2} factor of L2 is applied by the transform, not here.
  [[nodiscard]] std::complex<double> fourier(double u, Normalization norm = Normalization::l1) const {
    return self_->fourier(u, norm);
  }
  /// |ψ̂(u)| / max|ψ̂|, in [0, 1]; defined for u of either sign.
  [[nodiscard]] double relative_magnitude(double u) const { return self_->relative_magnitude(u); }

  /// Peak frequency u_p = argmax |ψ̂(u)| [rad per unit scale]: ω0 (Morlet), (β/γ)^{1/γ} (Morse),
  /// m (Paul), √m (DOG). A tone of angular frequency ω peaks (under L1) at scale s = u_p/ω.
  [[nodiscard]] double peak_frequency() const { return self_->peak_frequency(); }
  /// Fourier factor λ: the Fourier period of scale s is λ·s (TC98 Table 1; the ridge of an
  /// L2 scalogram): 4π/(ω0+√(2+ω0²)) Morlet, 2π/((β+½)/γ)^{1/γ} Morse, 4π/(2m+1) Paul,
  /// 2π/√(m+½) DOG.
  [[nodiscard]] double fourier_factor() const { return self_->fourier_factor(); }
  /// e-folding time of the cone of influence divided by the scale (TC98 Table 1):
  /// √2 (Morlet, DOG), 1/√2 (Paul), √2·√(βγ)/u_p (Morse: the Gaussian approximation of ψ̂
  /// around its peak, which reduces to √2 for the Morlet).
  [[nodiscard]] double coi_factor() const { return self_->coi_factor(); }

  using Band = WaveletBand;
  /// Smallest interval [u_lo, u_hi] outside which |ψ̂(u)| < tolerance·max|ψ̂| (u ≥ 0 part; for
  /// the real DOG the spectrum is symmetric). `tolerance` in (0, 1).
  [[nodiscard]] Band band(double tolerance) const { return self_->band(tolerance); }

 private:
  std::shared_ptr<const detail::AnyWaveletBase> self_;
  WaveletFamily family_ = WaveletFamily::custom;
  double p1_ = 0.0;
  double p2_ = 0.0;
};

/// Scale [s] whose peak frequency is `frequency` [Hz]: s = u_p / (2π f).
[[nodiscard]] double frequency_to_scale(const Wavelet& wavelet, double frequency);
/// Peak frequency [Hz] of scale `scale` [s]: f = u_p / (2π s).
[[nodiscard]] double scale_to_frequency(const Wavelet& wavelet, double scale);

}  // namespace phm::cwt

#include <phm/cwt/wavelet_impl.hpp>

#endif  // PHM_CWT_WAVELET_HPP
