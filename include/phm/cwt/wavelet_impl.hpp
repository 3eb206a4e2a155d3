// Definitions of the templates declared in phm/cwt/wavelet.hpp: the type erasure behind
// phm::cwt::Wavelet (included at the end of wavelet.hpp; not meant to be included alone).
#ifndef PHM_CWT_WAVELET_IMPL_HPP
#define PHM_CWT_WAVELET_IMPL_HPP

#include <phm/cwt/wavelet.hpp>

namespace phm::cwt {
namespace detail {

template <MotherWavelet W>
struct AnyWavelet final : AnyWaveletBase {
  explicit AnyWavelet(W w) : wavelet(std::move(w)) {}
  [[nodiscard]] std::string name() const override { return std::string(wavelet.name()); }
  [[nodiscard]] bool analytic() const override { return static_cast<bool>(wavelet.analytic()); }
  [[nodiscard]] std::complex<double> fourier(double u, Normalization norm) const override {
    return wavelet.fourier(u, norm);
  }
  [[nodiscard]] double relative_magnitude(double u) const override { return wavelet.relative_magnitude(u); }
  [[nodiscard]] double peak_frequency() const override { return wavelet.peak_frequency(); }
  [[nodiscard]] double fourier_factor() const override { return wavelet.fourier_factor(); }
  [[nodiscard]] double coi_factor() const override { return wavelet.coi_factor(); }
  [[nodiscard]] WaveletBand band(double tolerance) const override { return wavelet.band(tolerance); }
  W wavelet;
};

}  // namespace detail

template <class W>
  requires(!std::same_as<std::remove_cvref_t<W>, Wavelet> && MotherWavelet<W>)
Wavelet::Wavelet(W wavelet) : self_(std::make_shared<const detail::AnyWavelet<W>>(wavelet)) {
  // The built-ins keep their family and parameters, so parse(name()) and the enum still describe them.
  if constexpr (std::same_as<W, Morlet>) {
    family_ = WaveletFamily::morlet;
    p1_ = wavelet.omega0();
  } else if constexpr (std::same_as<W, Morse>) {
    family_ = WaveletFamily::morse;
    p1_ = wavelet.gamma();
    p2_ = wavelet.beta();
  } else if constexpr (std::same_as<W, Paul>) {
    family_ = WaveletFamily::paul;
    p1_ = wavelet.order();
  } else if constexpr (std::same_as<W, Dog>) {
    family_ = WaveletFamily::dog;
    p1_ = wavelet.order();
  }
}

}  // namespace phm::cwt

#endif  // PHM_CWT_WAVELET_IMPL_HPP
