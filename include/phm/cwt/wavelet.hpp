// Mother wavelets of phm::cwt, evaluated in closed form in the frequency domain.
//
// Every wavelet is described by its Fourier transform ψ̂(u) of the dimensionless argument
// u = s·ω (scale s in seconds times angular frequency ω in rad/s). Two normalizations are
// offered (see Normalization); the scale/frequency relations below are exact, not the
// FFT-peak estimate of PyWavelets' scale2frequency.
#ifndef PHM_CWT_WAVELET_HPP
#define PHM_CWT_WAVELET_HPP

#include <phm/core.hpp>

#include <complex>
#include <string>
#include <string_view>

namespace phm::cwt {

/// The wavelet families implemented.
enum class WaveletFamily {
  morlet,  ///< analytic Morlet (Gabor), parameter ω0 (Torrence & Compo 1998, Table 1)
  morse,   ///< generalized Morse, parameters γ and β (Lilly & Olhede 2009; MATLAB `cwt` default)
  paul,    ///< Paul of order m (Torrence & Compo 1998, Table 1); analytic
  dog,     ///< m-th derivative of a Gaussian (real-valued; m = 2 is the Mexican hat)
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

/// A mother wavelet: family and parameters, with its exact scale/frequency relations.
/// Cheap to copy; all members are pure functions of the parameters.
class Wavelet {
 public:
  /// Analytic Morlet: ψ̂0(u) = π^{-1/4} e^{-(u-ω0)²/2} H(u) (TC98 Table 1). Requires ω0 > 0.
  [[nodiscard]] static Wavelet morlet(double omega0 = 6.0);
  /// Generalized Morse: ψ̂(u) ∝ u^β e^{-u^γ} H(u); γ > 0, β > 0. MATLAB's default is γ=3, β=20
  /// (time-bandwidth product P² = βγ = 60).
  [[nodiscard]] static Wavelet morse(double gamma = 3.0, double beta = 20.0);
  /// Paul of order m ≥ 1: ψ̂0(u) = 2^m/√(m(2m−1)!) u^m e^{-u} H(u) (TC98 Table 1).
  [[nodiscard]] static Wavelet paul(int m = 4);
  /// Derivative of Gaussian of order m ≥ 1: ψ̂0(u) = −(i^m/√Γ(m+½)) u^m e^{-u²/2} (TC98 Table 1).
  [[nodiscard]] static Wavelet dog(int m = 2);
  /// The Mexican hat, DOG of order 2 (identical to PyWavelets' `mexh`).
  [[nodiscard]] static Wavelet mexican_hat() { return dog(2); }
  /// Parse "morlet", "morlet:7", "morse", "morse:3,20", "paul", "paul:4", "dog", "dog:6", "mexh".
  /// @throws phm::invalid_argument on an unknown name or bad parameters.
  [[nodiscard]] static Wavelet parse(std::string_view text);

  Wavelet() : Wavelet(morlet()) {}

  [[nodiscard]] WaveletFamily family() const noexcept { return family_; }
  /// First parameter: ω0 (Morlet), γ (Morse), m (Paul, DOG).
  [[nodiscard]] double first_parameter() const noexcept { return p1_; }
  /// Second parameter: β (Morse); 0 for the other families.
  [[nodiscard]] double second_parameter() const noexcept { return p2_; }
  /// True for the analytic families (Morlet, Morse, Paul): ψ̂(u) = 0 for u ≤ 0.
  [[nodiscard]] bool analytic() const noexcept { return family_ != WaveletFamily::dog; }
  /// Canonical name, parseable by parse(): "morlet:6", "morse:3,20", "paul:4", "dog:2".
  [[nodiscard]] std::string name() const;

  /// ψ̂(u) under `norm` (for l2: ψ̂0 with ∫|ψ̂0|² du = 1; for l1: scaled to peak 2 (analytic)
  /// or 1 (real)). The (2π s/δt)^{1/2} factor of L2 is applied by the transform, not here.
  [[nodiscard]] std::complex<double> fourier(double u, Normalization norm = Normalization::l1) const;
  /// |ψ̂(u)| / max|ψ̂|, in [0, 1]; defined for u of either sign.
  [[nodiscard]] double relative_magnitude(double u) const;

  /// Peak frequency u_p = argmax |ψ̂(u)| [rad per unit scale]: ω0 (Morlet), (β/γ)^{1/γ} (Morse),
  /// m (Paul), √m (DOG). A tone of angular frequency ω peaks (under L1) at scale s = u_p/ω.
  [[nodiscard]] double peak_frequency() const;
  /// Fourier factor λ: the Fourier period of scale s is λ·s (TC98 Table 1; the ridge of an
  /// L2 scalogram): 4π/(ω0+√(2+ω0²)) Morlet, 2π/((β+½)/γ)^{1/γ} Morse, 4π/(2m+1) Paul,
  /// 2π/√(m+½) DOG.
  [[nodiscard]] double fourier_factor() const;
  /// e-folding time of the cone of influence divided by the scale (TC98 Table 1):
  /// √2 (Morlet, DOG), 1/√2 (Paul), √2·√(βγ)/u_p (Morse: the Gaussian approximation of ψ̂
  /// around its peak, which reduces to √2 for the Morlet).
  [[nodiscard]] double coi_factor() const;

  /// Smallest interval [u_lo, u_hi] outside which |ψ̂(u)| < tolerance·max|ψ̂| (u ≥ 0 part; for
  /// the real DOG the spectrum is symmetric). `tolerance` in (0, 1).
  struct Band {
    double lo;
    double hi;
  };
  [[nodiscard]] Band band(double tolerance) const;

 private:
  Wavelet(WaveletFamily family, double p1, double p2);
  /// ln of |ψ̂0(u)| / max|ψ̂0| for u > 0 (log domain avoids overflow of u^m, u^β).
  [[nodiscard]] double log_relative(double u) const;

  WaveletFamily family_;
  double p1_;
  double p2_;
  double peak_;      // u_p
  double l2_peak_;   // max|ψ̂0| under L2
};

/// Scale [s] whose peak frequency is `frequency` [Hz]: s = u_p / (2π f).
[[nodiscard]] double frequency_to_scale(const Wavelet& wavelet, double frequency);
/// Peak frequency [Hz] of scale `scale` [s]: f = u_p / (2π s).
[[nodiscard]] double scale_to_frequency(const Wavelet& wavelet, double scale);

}  // namespace phm::cwt

#endif  // PHM_CWT_WAVELET_HPP
