// Length-M transforms done with the length-M/2 complex FFT (private to src/cwt). The transform of an
// even length M needs, besides its decimated inverse FFTs (lengths M/D, D >= 2), a forward real FFT
// of length M and, for the full-rate scales, an inverse complex FFT of length M. FFTW_ESTIMATE
// spends about as much CPU time planning those two lengths as `phm cwt --frames` spends executing
// all its FFTs of one block (measured, CPU time: 9 ms for the r2c plan of 131,072 points, 6 ms for
// the c2c one, 3 ms for the c2c of 65,536; docs/cwt.md, "Threads and FFTW"), so both are derived here
// from the M/2 plan, which the scales decimated by 2 need anyway:
//   * forward real FFT (the "two for one" packing, e.g. Press et al., Numerical Recipes §12.3):
//     z_n = x_{2n} + i x_{2n+1}, Z = DFT_{M/2}(z), then for k = 0 … M/2
//     X_k = (Z_k + conj Z_{M/2−k})/2 − (i/2) e^{−2πik/M} (Z_k − conj Z_{M/2−k})   (indices mod M/2);
//     the DFT is taken with the backward plan as Z = conj(IDFT(conj z));
//   * inverse complex FFT by decimation in time of the output (the first radix-2 step):
//     W_{2i} = IDFT_{M/2}(A)_i, A_k = Z_k + Z_{k+M/2};  W_{2i+1} = IDFT_{M/2}(B)_i, B_k = (Z_k − Z_{k+M/2}) ω^k,
//     ω = e^{2πi/M}, k < M/2 (the even samples in the first half of the work array, the odd ones in
//     the second).
// Both are exact identities; only the rounding differs from FFTW's own length-M plans (relative
// differences of a few 1e-16, tests/cwt/half_length_test.cpp).
#ifndef PHM_SRC_CWT_HALF_LENGTH_HPP
#define PHM_SRC_CWT_HALF_LENGTH_HPP

#include <phm/core.hpp>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace phm::cwt::detail {

/// a·b written out: std::complex's operator* calls __muldc3 (C Annex G infinities) per product.
template <class Scalar>
[[gnu::always_inline]] inline std::complex<Scalar> multiply(std::complex<Scalar> a, std::complex<Scalar> b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

/// True when the transform of length m runs on the m/2 plan: m a multiple of 16 (so that the second
/// half of a work array keeps the SIMD alignment of the first) and at least 32.
inline bool uses_half_length(Index m) { return m >= 32 && m % 16 == 0; }

/// ω^k = e^{2πik/M}, k = 0 … M/2 − 1 (M a multiple of 8): sin and cos are evaluated on the first
/// octant only (arguments 2πk/M <= π/4, where the rounding of the argument matters least) and the
/// rest follows by the exact symmetries e^{i(π/2−θ)} = i·conj(e^{iθ}) and e^{i(π/2+θ)} = i·e^{iθ}.
template <class Scalar>
void half_length_twiddles(Index m, std::complex<Scalar>* w) {
  const Index eighth = m / 8;
  const Index quarter = m / 4;
  std::vector<double> c(static_cast<std::size_t>(eighth + 1)), s(static_cast<std::size_t>(eighth + 1));
  for (Index k = 0; k <= eighth; ++k) {
    const double theta = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(m);
    c[static_cast<std::size_t>(k)] = std::cos(theta);
    s[static_cast<std::size_t>(k)] = std::sin(theta);
  }
  const auto at = [&](Index k) -> std::complex<double> {  // k in [0, M/4]
    if (k <= eighth) return {c[static_cast<std::size_t>(k)], s[static_cast<std::size_t>(k)]};
    const auto r = static_cast<std::size_t>(quarter - k);  // θ = π/2 − θ_r
    return {s[r], c[r]};
  };
  for (Index k = 0; k < m / 2; ++k) {
    const std::complex<double> v = k <= quarter ? at(k) : std::complex<double>(-at(k - quarter).imag(), at(k - quarter).real());
    w[k] = {static_cast<Scalar>(v.real()), static_cast<Scalar>(v.imag())};
  }
}

/// Packs a real signal of M samples, in place, as the M/2 complex values conj(z_n) = x_{2n} − i x_{2n+1}
/// (the input of the backward plan that computes Z = DFT(z)).
template <class Scalar>
void pack_conjugate(Scalar* x, Index m) {
  for (Index i = 1; i < m; i += 2) x[i] = -x[i];
}

/// The spectrum X_k, k = 0 … M/2, of the real signal from y = IDFT_{M/2}(conj z) (so Z_k = conj y_k);
/// w = half_length_twiddles(M).
template <class Scalar>
void real_spectrum_from_half(const std::complex<Scalar>* y, const std::complex<Scalar>* w, Index m,
                             std::complex<Scalar>* x) {
  using C = std::complex<Scalar>;
  const Index h = m / 2;
  const Scalar half = Scalar(0.5);
  for (Index k = 0; k <= h; ++k) {
    const C yk = y[k == h ? 0 : k];
    const C ymk = y[k == 0 ? 0 : h - k];  // = conj Z_{M/2−k}
    const C zk = std::conj(yk);
    const C even = (zk + ymk) * half;
    const C d = (zk - ymk) * half;
    const C odd(d.imag(), -d.real());  // −i·d
    // e^{−2πik/M} = conj ω^k; at k = M/2 it is −1.
    x[k] = k == h ? even - odd : even + multiply(std::conj(w[k]), odd);
  }
}

}  // namespace phm::cwt::detail

#endif  // PHM_SRC_CWT_HALF_LENGTH_HPP
