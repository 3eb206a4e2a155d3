// Cwt<Scalar>: FFTW plans made once, one r2c FFT per signal, one inverse c2c FFT per scale
// (at full length M, or at M/D for the multi-rate frames). Explicitly instantiated for
// double and float at the end of this file.
#include <phm/cwt/transform.hpp>

#include "fftw.hpp"
#include "half_length.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <type_traits>
#include <numbers>
#include <thread>
#include <utility>

namespace phm::cwt {

namespace detail {
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace detail

Index efficient_fft_length(Index n) {
  PHM_CHECK(n >= 1, "phm::cwt::efficient_fft_length", "length must be >= 1, got ", n);
  if (n < 8) return n;
  static constexpr Index mantissas[] = {8, 9, 10, 12, 14, 15};
  Index best = std::numeric_limits<Index>::max();
  for (Index power = 1; power <= n; power *= 2) {
    for (const Index m : mantissas) {
      const Index candidate = m * power;
      if (candidate >= n && candidate < best) best = candidate;
    }
  }
  return best;
}

Index multirate_decimation(double scale, const CwtOptions& options) {
  const Wavelet& wavelet = options.wavelet;
  if (!wavelet.analytic()) return 1;  // |W| of a real wavelet oscillates through zeros at the carrier
  const Wavelet::Band significant = wavelet.band(1e-4);
  // Band edges in cycles per sample: u / (2π s f_s); M/(2d) >= oversampling·width_bins with
  // width_bins = width·M is this inequality divided by M.
  const double per_unit = 1.0 / (2.0 * std::numbers::pi * scale * options.sampling_rate);
  const double width = std::min(significant.hi * per_unit, 0.5) - significant.lo * per_unit;
  const double limit = 1.0 / (options.multirate_oversampling * width);
  Index d = 1;
  while (static_cast<double>(2 * d) <= limit && d < (Index{1} << 30)) d *= 2;
  return d;
}

namespace {

using detail::AlignedArray;
using detail::Fftw;

/// Index of the padded sample at offset t from the first signal sample (t may lie outside
/// [0, N)), for the mirror paddings.
Index mirror_index(Index t, Index n, bool repeat_edge) {
  if (n == 1) return 0;
  const Index period = repeat_edge ? 2 * n : 2 * n - 2;
  Index r = t % period;
  if (r < 0) r += period;
  if (r >= n) r = repeat_edge ? period - 1 - r : period - r;
  return r;
}

/// log(c_i) and 1/c_i at the centres c_i = 1 + (i + ½)/128 of the 128 equal parts of [1, 2)
/// (c_i has 8 significant bits, so m − c_i is exact for m in part i).
struct Log1pTable {
  static constexpr int bits = 7;
  std::array<double, 1 << bits> inverse{};
  std::array<double, 1 << bits> log{};
  Log1pTable() {
    for (int i = 0; i < (1 << bits); ++i) {
      const double x = (static_cast<double>(i) + 0.5) / static_cast<double>(1 << bits);  // exact
      inverse[static_cast<std::size_t>(i)] = 1.0 / (1.0 + x);
      log[static_cast<std::size_t>(i)] = std::log1p(x);
    }
  }
};

const Log1pTable& log1p_table() {
  static const Log1pTable table;
  return table;
}

/// In place: v[i] <- log(1 + v[i]) for v[i] = |W| >= 0, branch-free and without division, so that
/// the compiler vectorizes it (glibc's log1p is a scalar call; the previous atanh-series form needed
/// two divisions per value, the bottleneck of the frames). z = 1 + |W| = 2^e·m, m in [1, 2); the top
/// 7 bits of m pick the table entry c (Log1pTable), r = (m − c)/c with |r| < 2^-8 (m − c exact, the
/// product by the rounded 1/c adds < 3e-16 relative to r), and
///   log z = e·ln2 + log c + log(1 + r),   log(1 + r) = r − r²/2 + … + r⁷/7   (truncation < r⁸/8 < 3e-20),
/// plus the log1p rounding correction (|W| − (z − 1))/z, with 1/z taken as 2^-e/c (0.4 % off a term
/// below 1.2e-16). ln 2 is split (fdlibm's ln2_hi has 21 trailing zero bits: e·ln2_hi is exact).
/// Error ~1e-16 relative (tested against std::log1p to 1e-15). Only IEEE +, −, × (no FMA is
/// enabled) and exact table reads, so every vector width rounds alike.
constexpr double ln2_hi = 6.93147180369123816490e-01;  // 0x3FE62E42FEE00000
constexpr double ln2_lo = 1.90821492927058770002e-10;  // ln 2 − ln2_hi

template <class Scalar>
[[gnu::always_inline]] inline void log1p_of_magnitudes(Scalar* v, Index count) {
  constexpr int shift = 52 - Log1pTable::bits;
  const Log1pTable& table = log1p_table();
  const double* inverse = table.inverse.data();
  const double* logc = table.log.data();
  for (Index i = 0; i < count; ++i) {
    const double y = static_cast<double>(v[i]);
    const double z = 1.0 + y;
    const std::uint64_t u = std::bit_cast<std::uint64_t>(z);
    const std::uint64_t biased = u >> 52;  // z >= 1: no sign bit
    const std::uint64_t part = (u >> shift) & ((1u << Log1pTable::bits) - 1);
    const double m = std::bit_cast<double>((u & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL);
    const double c = std::bit_cast<double>(0x3FF0000000000000ULL | (part << shift) | (std::uint64_t{1} << (shift - 1)));
    const double e = std::bit_cast<double>(0x4330000000000000ULL | biased) - (4503599627370496.0 + 1023.0);
    const double two_to_minus_e = std::bit_cast<double>((2046 - biased) << 52);
    const double inv_c = inverse[part];
    const double r = (m - c) * inv_c;
    const double poly =
        r + r * r * (-0.5 + r * (1.0 / 3 + r * (-0.25 + r * (0.2 + r * (-1.0 / 6 + r * (1.0 / 7))))));
    const double correction = (y - (z - 1.0)) * (two_to_minus_e * inv_c);
    v[i] = static_cast<Scalar>(e * ln2_hi + (logc[part] + (poly + (e * ln2_lo + correction))));
  }
}

template <class Scalar>
void log1p_sqrt_portable(Scalar* v, Index count) {
  // Correctly rounded vector sqrt (std::sqrt may set errno, which blocks vectorization; Eigen's
  // float sqrt is an rsqrt estimate plus a Newton step, 1 ulp off at times).
  Index i = 0;
#if defined(__SSE2__)
  if constexpr (std::is_same_v<Scalar, double>) {
    for (; i + 2 <= count; i += 2) _mm_storeu_pd(v + i, _mm_sqrt_pd(_mm_loadu_pd(v + i)));
  } else {
    for (; i + 4 <= count; i += 4) _mm_storeu_ps(v + i, _mm_sqrt_ps(_mm_loadu_ps(v + i)));
  }
#endif
  for (; i < count; ++i) v[i] = std::sqrt(v[i]);
  log1p_of_magnitudes(v, count);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define PHM_CWT_AVX2_PATH 1
/// log1p_of_magnitudes on four doubles: the same IEEE operations in the same order (the table is
/// read by gathers), so the bytes equal the scalar path's (tested).
[[gnu::target("avx2")]] inline __m256d log1p_avx2(__m256d y, const double* inverse, const double* logc) {
  constexpr int shift = 52 - Log1pTable::bits;
  const __m256i u = _mm256_castpd_si256(_mm256_add_pd(_mm256_set1_pd(1.0), y));
  const __m256d z = _mm256_castsi256_pd(u);
  const __m256i biased = _mm256_srli_epi64(u, 52);
  const __m256i part = _mm256_and_si256(_mm256_srli_epi64(u, shift), _mm256_set1_epi64x((1 << Log1pTable::bits) - 1));
  const __m256d m = _mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(u, _mm256_set1_epi64x(0x000FFFFFFFFFFFFFLL)),
                                                        _mm256_set1_epi64x(0x3FF0000000000000LL)));
  const __m256d c = _mm256_castsi256_pd(_mm256_or_si256(
      _mm256_slli_epi64(part, shift), _mm256_set1_epi64x(0x3FF0000000000000LL | (std::int64_t{1} << (shift - 1)))));
  const __m256d e = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(_mm256_set1_epi64x(0x4330000000000000LL), biased)),
                                  _mm256_set1_pd(4503599627370496.0 + 1023.0));
  const __m256d two_to_minus_e =
      _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_sub_epi64(_mm256_set1_epi64x(2046), biased), 52));
  const __m256d inv_c = _mm256_i64gather_pd(inverse, part, 8);
  const __m256d log_c = _mm256_i64gather_pd(logc, part, 8);
  const __m256d r = _mm256_mul_pd(_mm256_sub_pd(m, c), inv_c);
  // -0.5 + r·(1/3 + r·(−1/4 + r·(1/5 + r·(−1/6 + r·(1/7))))), innermost first (the scalar order)
  __m256d p = _mm256_set1_pd(1.0 / 7);
  for (const double coefficient : {-1.0 / 6, 0.2, -0.25, 1.0 / 3, -0.5})
    p = _mm256_add_pd(_mm256_set1_pd(coefficient), _mm256_mul_pd(r, p));
  const __m256d poly = _mm256_add_pd(r, _mm256_mul_pd(_mm256_mul_pd(r, r), p));
  const __m256d correction = _mm256_mul_pd(_mm256_sub_pd(y, _mm256_sub_pd(z, _mm256_set1_pd(1.0))),
                                           _mm256_mul_pd(two_to_minus_e, inv_c));
  const __m256d tail = _mm256_add_pd(poly, _mm256_add_pd(_mm256_mul_pd(e, _mm256_set1_pd(ln2_lo)), correction));
  return _mm256_add_pd(_mm256_mul_pd(e, _mm256_set1_pd(ln2_hi)), _mm256_add_pd(log_c, tail));
}

/// The last count < 8 values of the vector paths, compiled for the baseline (no FMA can be
/// contracted into it, as AVX-512F would allow), so that every path rounds them alike.
template <class Scalar>
[[gnu::noinline]] void log1p_sqrt_tail(Scalar* v, Index count) {
  for (Index i = 0; i < count; ++i) v[i] = std::sqrt(v[i]);
  log1p_of_magnitudes(v, count);
}

// GCC 12 reports the undefined pass-through operands of its own AVX-512 intrinsics as (maybe-)uninitialized.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
/// The same on eight doubles (AVX-512F, chosen at run time where the CPU has it: measured 1.23 against
/// 2.15 ns per value for the AVX2 path on the development machine, an AMD EPYC whose gathers are slow).
/// AVX-512F carries FMA, which GCC would contract a·b + c into (-ffp-contract=fast is its default):
/// fp-contract=off keeps the bytes of the other paths.
[[gnu::target("avx512f"), gnu::optimize("fp-contract=off")]] inline __m512d log1p_avx512(__m512d y, const double* inverse, const double* logc) {
  constexpr int shift = 52 - Log1pTable::bits;
  const __m512i u = _mm512_castpd_si512(_mm512_add_pd(_mm512_set1_pd(1.0), y));
  const __m512d z = _mm512_castsi512_pd(u);
  const __m512i biased = _mm512_srli_epi64(u, 52);
  const __m512i part = _mm512_and_si512(_mm512_srli_epi64(u, shift), _mm512_set1_epi64((1 << Log1pTable::bits) - 1));
  const __m512d m = _mm512_castsi512_pd(_mm512_or_si512(_mm512_and_si512(u, _mm512_set1_epi64(0x000FFFFFFFFFFFFFLL)),
                                                        _mm512_set1_epi64(0x3FF0000000000000LL)));
  const __m512d c = _mm512_castsi512_pd(_mm512_or_si512(
      _mm512_slli_epi64(part, shift), _mm512_set1_epi64(0x3FF0000000000000LL | (std::int64_t{1} << (shift - 1)))));
  const __m512d e = _mm512_sub_pd(_mm512_castsi512_pd(_mm512_or_si512(_mm512_set1_epi64(0x4330000000000000LL), biased)),
                                  _mm512_set1_pd(4503599627370496.0 + 1023.0));
  const __m512d two_to_minus_e =
      _mm512_castsi512_pd(_mm512_slli_epi64(_mm512_sub_epi64(_mm512_set1_epi64(2046), biased), 52));
  const __m512d inv_c = _mm512_i64gather_pd(part, inverse, 8);
  const __m512d log_c = _mm512_i64gather_pd(part, logc, 8);
  const __m512d r = _mm512_mul_pd(_mm512_sub_pd(m, c), inv_c);
  __m512d p = _mm512_set1_pd(1.0 / 7);
  for (const double coefficient : {-1.0 / 6, 0.2, -0.25, 1.0 / 3, -0.5})
    p = _mm512_add_pd(_mm512_set1_pd(coefficient), _mm512_mul_pd(r, p));
  const __m512d poly = _mm512_add_pd(r, _mm512_mul_pd(_mm512_mul_pd(r, r), p));
  const __m512d correction = _mm512_mul_pd(_mm512_sub_pd(y, _mm512_sub_pd(z, _mm512_set1_pd(1.0))),
                                           _mm512_mul_pd(two_to_minus_e, inv_c));
  const __m512d tail = _mm512_add_pd(poly, _mm512_add_pd(_mm512_mul_pd(e, _mm512_set1_pd(ln2_lo)), correction));
  return _mm512_add_pd(_mm512_mul_pd(e, _mm512_set1_pd(ln2_hi)), _mm512_add_pd(log_c, tail));
}

template <class Scalar>
[[gnu::target("avx512f"), gnu::optimize("fp-contract=off")]] void log1p_sqrt_avx512(Scalar* v, Index count) {
  const Log1pTable& table = log1p_table();
  Index i = 0;
  if constexpr (std::is_same_v<Scalar, double>) {
    for (; i + 8 <= count; i += 8)
      _mm512_storeu_pd(v + i, log1p_avx512(_mm512_sqrt_pd(_mm512_loadu_pd(v + i)), table.inverse.data(), table.log.data()));
  } else {
    for (; i + 8 <= count; i += 8) {
      const __m512d y = _mm512_cvtps_pd(_mm256_sqrt_ps(_mm256_loadu_ps(v + i)));
      _mm256_storeu_ps(v + i, _mm512_cvtpd_ps(log1p_avx512(y, table.inverse.data(), table.log.data())));
    }
  }
  log1p_sqrt_tail(v + i, count - i);
}

#pragma GCC diagnostic pop

/// The sqrt and the log on 256-bit vectors, for CPUs with AVX2 (chosen at run time: the library is
/// built for baseline x86-64, whose 128-bit vectors made this loop a fifth of `phm cwt --frames`).
/// Correctly rounded sqrt at any width and no FMA: the bytes equal the portable path's (tested).
template <class Scalar>
[[gnu::target("avx2")]] void log1p_sqrt_avx2(Scalar* v, Index count) {
  const Log1pTable& table = log1p_table();
  Index i = 0;
  if constexpr (std::is_same_v<Scalar, double>) {
    for (; i + 4 <= count; i += 4)
      _mm256_storeu_pd(v + i, log1p_avx2(_mm256_sqrt_pd(_mm256_loadu_pd(v + i)), table.inverse.data(), table.log.data()));
  } else {
    for (; i + 4 <= count; i += 4) {
      const __m256d y = _mm256_cvtps_pd(_mm_sqrt_ps(_mm_loadu_ps(v + i)));
      _mm_storeu_ps(v + i, _mm256_cvtpd_ps(log1p_avx2(y, table.inverse.data(), table.log.data())));
    }
  }
  log1p_sqrt_tail(v + i, count - i);
}

#endif

}  // namespace

namespace detail {
/// Which log1p_sqrt_inplace path runs: the widest the CPU has (AVX-512F, AVX2, portable) by default;
/// cwt_use_avx512 = false stops at AVX2, cwt_use_avx2 = false forces the portable one (tests compare them).
std::atomic<bool> cwt_use_avx2{true};
std::atomic<bool> cwt_use_avx512{true};
}  // namespace detail

namespace {

/// In place: v[i] <- log(1 + sqrt(v[i])) for v[i] >= 0 (v holds |W|²).
template <class Scalar>
void log1p_sqrt_inplace(Scalar* v, Index count) {
#if defined(PHM_CWT_AVX2_PATH)
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  static const bool has_avx512 = __builtin_cpu_supports("avx512f");
  const bool vector = detail::cwt_use_avx2.load(std::memory_order_relaxed);
  if (has_avx512 && vector && detail::cwt_use_avx512.load(std::memory_order_relaxed)) {
    log1p_sqrt_avx512(v, count);
    return;
  }
  if (has_avx2 && vector) {
    log1p_sqrt_avx2(v, count);
    return;
  }
#endif
  log1p_sqrt_portable(v, count);
}

}  // namespace

/// Copy n complex values to the (large, not re-read soon) output matrix. For double on SSE2,
/// non-temporal stores skip the read-for-ownership of the destination cache lines, which
/// halves the memory traffic of writing an N × S scalogram.
template <class Scalar>
void copy_streaming(const std::complex<Scalar>* from, Index n, std::complex<Scalar>* to) {
#if defined(__SSE2__)
  if constexpr (std::is_same_v<Scalar, double>) {
    if (reinterpret_cast<std::uintptr_t>(to) % 16 == 0) {
      const auto* src = reinterpret_cast<const double*>(from);
      auto* dst = reinterpret_cast<double*>(to);
      for (Index i = 0; i < n; ++i) _mm_stream_pd(dst + 2 * i, _mm_loadu_pd(src + 2 * i));
      _mm_sfence();
      return;
    }
  }
#endif
  std::copy(from, from + n, to);
}

/// copy_streaming from the two halves of a full-rate output on the M/2 plan (even padded positions
/// in data[0, half), odd ones in data[half, 2·half)): to[t] = W at position first + t.
template <class Scalar>
void copy_streaming_split(const std::complex<Scalar>* data, Index half, Index first, Index n, std::complex<Scalar>* to) {
  const auto at = [&](Index q) { return data + (q & 1) * half + (q >> 1); };
#if defined(__SSE2__)
  if constexpr (std::is_same_v<Scalar, double>) {
    if (reinterpret_cast<std::uintptr_t>(to) % 16 == 0) {
      auto* dst = reinterpret_cast<double*>(to);
      for (Index i = 0; i < n; ++i) _mm_stream_pd(dst + 2 * i, _mm_loadu_pd(reinterpret_cast<const double*>(at(first + i))));
      _mm_sfence();
      return;
    }
  }
#endif
  for (Index i = 0; i < n; ++i) to[i] = *at(first + i);
}

template <class Scalar>
struct Cwt<Scalar>::Impl {
  using Complex = std::complex<Scalar>;
  using F = Fftw<Scalar>;

  struct Band {
    Index k_lo = 0;                // first stored bin
    Index k_hi = -1;               // last stored bin (k_hi < k_lo: empty)
    const Scalar* filter = nullptr;  // c(s)·|ψ̂(s ω_k)|/M for k in [k_lo, k_hi], in Bank::filters
    Index decimation = 1;          // multi-rate factor D (divides M)
    std::size_t plan_slot = 0;     // inverse plan of length M/D (unused when D = 1 and Bank::half)
  };

  /// The coefficients of one scale as the inverse FFT left them: W at padded position i·decimation
  /// is (*this)[i], i < length; with `half` > 0 (full rate on the M/2 plan, half_length.hpp) the even
  /// positions are data[0 … half) and the odd ones data[half … 2·half).
  struct Samples {
    const Complex* data = nullptr;
    Index decimation = 1;
    Index length = 0;
    Index half = 0;

    [[nodiscard]] Complex operator[](Index i) const { return half ? data[(i & 1) * half + (i >> 1)] : data[i]; }
    /// to[t] = (*this)[first + t], t < count <= length − first (the full-rate output columns).
    void copy(Index first, Index count, Complex* to) const {
      if (half == 0) copy_streaming(data + first, count, to);
      else copy_streaming_split(data, half, first, count, to);
    }
    /// g[t] = |W|² at decimated index first + t (taken modulo length: the padding wraps), t < count.
    void norms(Index first, Index count, Scalar* g) const {
      Index i = (first % length + length) % length;
      Index t = 0;
      while (t < count) {
        if (half == 0) {  // contiguous runs up to the wrap (vectorizable)
          const Index run = std::min(count - t, length - i);
          for (Index r = 0; r < run; ++r) g[t + r] = std::norm(data[i + r]);
          t += run;
          i = 0;
        } else if ((i & 1) != 0 || count - t < 2) {
          g[t++] = std::norm((*this)[i]);
          if (++i == length) i = 0;
        } else {  // pairs (even, odd) from the two halves
          const Index pairs = std::min((count - t) / 2, (length - i) / 2);
          const Complex* even = data + i / 2;
          const Complex* odd = data + half + i / 2;
          for (Index p = 0; p < pairs; ++p) {
            g[t + 2 * p] = std::norm(even[p]);
            g[t + 2 * p + 1] = std::norm(odd[p]);
          }
          t += 2 * pairs;
          i += 2 * pairs;
          if (i == length) i = 0;
        }
      }
    }
  };

  /// What depends only on the FFT length M, the scales and the options, so that transforms of
  /// different signal lengths with the same M share it (Cwt::for_length): the per-scale filters,
  /// the FFTW plans, and the work arrays reused by every call (the padded signal, its spectrum and
  /// per worker the product array of length M, kept all zero between uses).
  struct Bank {
    Index m = 0;
    std::vector<Band> bands;
    std::unique_ptr<AlignedArray<Scalar, Scalar>> filters;  // every band's filter, back to back
    /// Length-M FFTs on the M/2 plan (half_length.hpp; M a multiple of 16): no r2c and no length-M
    /// plan is made, `twiddles` holds e^{2πik/M}, k < M/2.
    bool half = false;
    std::unique_ptr<AlignedArray<Complex, Scalar>> twiddles;
    std::size_t half_slot = 0;  // the plan of length M/2 (half)
    std::size_t full_slot = 0;  // the plan of length M (not half)
    typename F::Plan forward = nullptr;  // r2c of length M (not half)
    std::vector<std::pair<Index, typename F::Plan>> inverse;  // (length, plan)
    mutable detail::ArrayPool<Scalar, Scalar> signal_pool;
    mutable detail::ArrayPool<Complex, Scalar> spectrum_pool;
    mutable detail::ArrayPool<Complex, Scalar> product_pool;
    mutable detail::ArrayPool<Scalar, Scalar> scratch_pool;  // per worker, M + 8 values

    explicit Bank(Index length) : m(length) {}
    ~Bank() {
      std::lock_guard<std::mutex> lock(detail::fftw_planner_mutex());
      if (forward) F::destroy(forward);
      for (auto& [length, plan] : inverse) F::destroy(plan);
    }
    Bank(const Bank&) = delete;
    Bank& operator=(const Bank&) = delete;

    /// The inverse plan of `length` (made once; the caller holds the planner mutex).
    std::size_t plan_for(Index length, unsigned flags) {
      for (std::size_t i = 0; i < inverse.size(); ++i)
        if (inverse[i].first == length) return i;
      // In place: FFTW_ESTIMATE's in-place plans of the lengths used here run up to twice as fast
      // as its out-of-place ones (bench/cwt.cpp, "inverse_fft"). From 4096 to 32768 points its
      // estimate picks buffered plans; without buffering they ran 1.3-2.1x faster (FFTW 3.3.10,
      // 4096: 15 -> 11 us, 8192: 46 -> 22 us, 16384: 97 -> 65 us, 32768: 199 -> 134 us; at 2048
      // and 65536 it made no gain or was slower).
      const unsigned extra = length >= 4096 && length <= 32768 ? FFTW_NO_BUFFERING : 0u;
      AlignedArray<Complex, Scalar> in(static_cast<std::size_t>(length));
      auto plan = F::plan_backward(static_cast<int>(length), detail::as_fftw(in.data()), detail::as_fftw(in.data()),
                                   flags | extra);
      if (plan == nullptr)
        phm::detail::raise<runtime_error>("phm::cwt::Cwt: FFTW could not plan an inverse FFT of length ", length);
      inverse.emplace_back(length, plan);
      return inverse.size() - 1;
    }
  };

  Index n = 0;
  Index m = 0;
  Index pad = 0;
  CwtOptions options;
  Vector scales;
  Vector frequencies;
  /// The cone of influence, computed on first use (the frames never need it, and for a long
  /// block its first touch costs page faults): coi_once guards it, so a const Cwt stays thread-safe.
  mutable Vector coi;
  mutable std::once_flag coi_once;
  const Vector& cone_of_influence() const {
    std::call_once(coi_once, [this] { fill_coi(); });
    return coi;
  }
  /// Cone of influence (TC98 §3g): the e-folding time coi_factor·s equals the distance to the edge.
  void fill_coi() const;
  bool analytic = true;
  Complex phase{1, 0};  // constant phase of ψ̂* (DOG: conj(−i^m)); 1 for the analytic wavelets
  std::shared_ptr<Bank> bank;

  /// @param donor a bank to share when its FFT length is this transform's (else one is built)
  Impl(Index signal_length, const Eigen::Ref<const Vector>& scales_in, const CwtOptions& opts,
       std::shared_ptr<Bank> donor = nullptr);
  /// Argument checks of the constructor (sizes, options, scales below the Nyquist frequency).
  void validate() const;
  /// Padding p and FFT length M.
  void plan_padding();
  /// The plans, and per scale the stored filter band c(s)·|ψ̂(s ω_k)|/M, the multi-rate
  /// decimation and its plan.
  void build_bank(std::complex<double> ph);
  /// One band's filter values c(s)·|ψ̂(s ω_k)|/M, k = k_lo … k_hi, into `filter` (band.filter;
  /// per_unit: bins per unit of u). `octave`: the filled band of the scale 2s, whose values it may
  /// reuse, or nullptr.
  void fill_filter(const Band& band, double per_unit, double s, std::complex<double> ph, const Band* octave,
                   Scalar* filter) const;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  /// Pooling weights of the decimated samples of every window, per decimation D. Sample n
  /// sits at padded position q = n + pad, between decimated points i = ⌊q/D⌋ and i + 1, and is
  /// interpolated by the 4-point Lagrange cubic through i − 1 … i + 2 (plain mean when D = 1).
  struct Weights {
    Index j_min = 0;            // first decimated index used by any window (may be −1: wraps)
    Index j_max = 0;            // last (may reach the inverse length: wraps)
    std::vector<Index> first;   // per window: first decimated index
    std::vector<Index> offset;  // per window: start of its phase's pattern in `w`
    std::vector<Index> count;
    std::vector<double> w;      // empty for D = 1: every weight is `uniform`
    double uniform = 0.0;       // D = 1: 1/L, the plain mean
  };
  using WeightSet = std::map<Index, Weights>;

  mutable std::mutex pooling_mutex;
  mutable std::map<std::tuple<Index, Index, bool>, std::shared_ptr<const WeightSet>> pooling_cache;

  /// The cubic pooling weights of one window whose first padded sample a has phase r0 = a mod D,
  /// relative to its first decimated index ⌊a/D⌋ − 1: they depend on r0 alone (not on a), so the
  /// windows of one phase share one pattern (at most D of them, instead of one per window). `cubic`
  /// holds the four weights (times 1/L) per sub-position r/D; `local` is zeroed, (r0+L−1)/D + 4 long.
  static void phase_pattern(Index wl, Index d, Index r0, const std::vector<std::array<double, 4>>& cubic,
                            double* local) {
    Index i = 0;
    Index r = r0;
    for (Index q = 0; q < wl; ++q) {
      const auto& c = cubic[static_cast<std::size_t>(r)];
      double* at = local + i;
      at[0] += c[0];
      at[1] += c[1];
      at[2] += c[2];
      at[3] += c[3];
      if (++r == d) {
        r = 0;
        ++i;
      }
    }
  }

  /// The weights of decimation d: one pattern per phase (a mod D) met, per window its first index,
  /// its count and which pattern it uses (plain mean 1/L when d = 1).
  Weights weights_for(Index d, Index wl, Index hop, Index windows) const {
    Weights wt;
    const double inv = 1.0 / static_cast<double>(wl);
    // Cubic weights for the D sub-positions f = r/D, r = 0 … D−1.
    std::vector<std::array<double, 4>> cubic(static_cast<std::size_t>(d));
    for (Index r = 0; r < d; ++r) {
      const double f = static_cast<double>(r) / static_cast<double>(d);
      cubic[static_cast<std::size_t>(r)] = {inv * (-f * (f - 1.0) * (f - 2.0) / 6.0),
                                            inv * ((f + 1.0) * (f - 1.0) * (f - 2.0) / 2.0),
                                            inv * (-(f + 1.0) * f * (f - 2.0) / 2.0),
                                            inv * ((f + 1.0) * f * (f - 1.0) / 6.0)};
    }
    if (d == 1) wt.uniform = inv;  // not stored: every weight is 1/L
    std::vector<Index> pattern_at(static_cast<std::size_t>(d), -1);  // offset in w per phase
    wt.first.reserve(static_cast<std::size_t>(windows));
    wt.offset.reserve(static_cast<std::size_t>(windows));
    wt.count.reserve(static_cast<std::size_t>(windows));
    for (Index w = 0; w < windows; ++w) {
      const Index a = w * hop + pad;
      // decimated indices [j0, j1] that window w reads
      const Index j0 = d == 1 ? a : a / d - 1;
      const Index j1 = d == 1 ? a + wl - 1 : (a + wl - 1) / d + 2;
      Index offset = 0;
      if (d > 1) {
        Index& at = pattern_at[static_cast<std::size_t>(a % d)];
        if (at < 0) {
          at = static_cast<Index>(wt.w.size());
          wt.w.resize(wt.w.size() + static_cast<std::size_t>(j1 - j0 + 1), 0.0);
          phase_pattern(wl, d, a % d, cubic, wt.w.data() + at);
        }
        offset = at;
      }
      wt.first.push_back(j0);
      wt.offset.push_back(offset);
      wt.count.push_back(j1 - j0 + 1);
      if (w == 0) wt.j_min = j0;
      wt.j_max = std::max(wt.j_max, j1);
    }
    return wt;
  }

  std::shared_ptr<const WeightSet> pooling_weights(Index wl, Index hop, Index windows, bool multirate) const {
    const auto key = std::make_tuple(wl, hop, multirate);
    {
      std::lock_guard<std::mutex> lock(pooling_mutex);
      const auto it = pooling_cache.find(key);
      if (it != pooling_cache.end()) return it->second;
    }
    auto set = std::make_shared<WeightSet>();
    for (const auto& band : bank->bands) {
      const Index d = multirate ? band.decimation : 1;
      if (!set->count(d)) set->emplace(d, weights_for(d, wl, hop, windows));
    }
    std::lock_guard<std::mutex> lock(pooling_mutex);
    return pooling_cache.emplace(key, std::move(set)).first->second;
  }

  /// out[w] = Σ_i weight_i·g[first_w − j_min + i] per window w: four windows at a time where their
  /// counts agree, as four independent sums (each added in the one-window order, so the bytes are
  /// those of the plain loop) rather than one chain of dependent additions.
  static void pool(const Weights& wt, const Scalar* g, Index windows, Scalar* out) {
    const auto weights_of = [&](Index w) { return wt.w.empty() ? nullptr : wt.w.data() + wt.offset[static_cast<std::size_t>(w)]; };
    const auto samples_of = [&](Index w) { return g + (wt.first[static_cast<std::size_t>(w)] - wt.j_min); };
    const auto weight = [&](const double* wp, Index i) { return wp ? wp[i] : wt.uniform; };
    const auto single = [&](Index w) {
      const Scalar* gp = samples_of(w);
      const double* wp = weights_of(w);
      double sum = 0.0;
      for (Index i = 0; i < wt.count[static_cast<std::size_t>(w)]; ++i) sum += weight(wp, i) * static_cast<double>(gp[i]);
      out[w] = static_cast<Scalar>(sum);
    };
    for (Index w = 0; w < windows; w += 4) {
      const Index count = wt.count[static_cast<std::size_t>(w)];
      bool equal = w + 4 <= windows;
      for (Index v = 1; equal && v < 4; ++v) equal = wt.count[static_cast<std::size_t>(w + v)] == count;
      if (!equal) {
        for (Index v = w; v < std::min(w + 4, windows); ++v) single(v);
        continue;
      }
      const Scalar* g0 = samples_of(w);
      const Scalar* g1 = samples_of(w + 1);
      const Scalar* g2 = samples_of(w + 2);
      const Scalar* g3 = samples_of(w + 3);
      const double* w0 = weights_of(w);
      const double* w1 = weights_of(w + 1);
      const double* w2 = weights_of(w + 2);
      const double* w3 = weights_of(w + 3);
      double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
      for (Index i = 0; i < count; ++i) {
        s0 += weight(w0, i) * static_cast<double>(g0[i]);
        s1 += weight(w1, i) * static_cast<double>(g1[i]);
        s2 += weight(w2, i) * static_cast<double>(g2[i]);
        s3 += weight(w3, i) * static_cast<double>(g3[i]);
      }
      out[w] = static_cast<Scalar>(s0);
      out[w + 1] = static_cast<Scalar>(s1);
      out[w + 2] = static_cast<Scalar>(s2);
      out[w + 3] = static_cast<Scalar>(s3);
    }
  }

  void check_signal(const Eigen::Ref<const VectorX<Scalar>>& signal, const char* where) const {
    PHM_CHECK(signal.size() == n, where, "signal has ", signal.size(), " samples but the transform was built for ", n);
    check_all_finite(signal, where, "signal");
  }

  void fill_padded(const Scalar* x, Scalar* buffer) const {
    double mean = 0.0;
    if (options.remove_mean) {
      for (Index i = 0; i < n; ++i) mean += static_cast<double>(x[i]);
      mean /= static_cast<double>(n);
    }
    const auto mean_s = static_cast<Scalar>(mean);
    for (Index i = 0; i < n; ++i) buffer[pad + i] = x[i] - mean_s;
    for (Index i = 0; i < m; ++i) {
      const Index t = i - pad;
      if (t >= 0 && t < n) continue;
      switch (options.padding) {
        case Padding::zero:
        case Padding::periodic: buffer[i] = Scalar(0); break;
        case Padding::reflect: buffer[i] = x[mirror_index(t, n, false)] - mean_s; break;
        case Padding::symmetric: buffer[i] = x[mirror_index(t, n, true)] - mean_s; break;
      }
    }
  }

  /// z[k mod L] += X_k·c(s)·ψ̂*(s ω_k) over the scale's stored band (and, for the real DOG, the
  /// conjugate at the mirror bin M − k): folding the spectrum onto length L = M/D samples W at
  /// every D-th padded position exactly. z must be all zero on entry.
  void fill_product(const Band& band, const Complex* spectrum, Index length, Complex* z) const {
    const Scalar* f = band.filter;
    if (length == m && analytic) {
      for (Index k = band.k_lo; k <= band.k_hi; ++k) z[k] = spectrum[k] * f[k - band.k_lo];
      return;
    }
    // Indices advance incrementally (no integer division in the loop).
    Index r = band.k_lo % length;
    Index mirror = (m - band.k_lo) % length;
    for (Index k = band.k_lo; k <= band.k_hi; ++k) {
      Complex y = spectrum[k] * f[k - band.k_lo];
      if (!analytic) {
        y *= phase;
        if (k != 0 && 2 * k != m) z[mirror] += std::conj(y);
      }
      z[r] += y;
      if (++r == length) r = 0;
      mirror = (mirror == 0 ? length : mirror) - 1;
    }
  }

  /// The full-rate product Z_k = X_k·c(s)·ψ̂*(s ω_k) (and the DOG's mirror bins) as the two inputs of
  /// the M/2 inverse FFTs (half_length.hpp): A_k = Z_k + Z_{k+M/2} in z[0, M/2), B_k = (Z_k − Z_{k+M/2})·ω^k
  /// in z[M/2, M). Analytic wavelets write every value (z may hold anything on entry); the DOG adds
  /// its mirror bins (z must be all zero on entry).
  void fill_split(const Band& band, const Complex* spectrum, Complex* z) const {
    const Index h = m / 2;
    const Complex* w = bank->twiddles->data();
    const Scalar* f = band.filter;
    Complex* a = z;
    Complex* b = z + h;
    const auto add = [&](Index q, Complex v) {
      if (q < h) {
        a[q] += v;
        b[q] += detail::multiply(v, w[q]);
      } else {
        a[q - h] += v;
        b[q - h] -= detail::multiply(v, w[q - h]);
      }
    };
    if (analytic) {
      // Outside the band both inputs are zero: written here, so that the array needs no clearing
      // after the in-place FFTs (one pass over 2M values fewer per full-rate scale).
      const Index lo = std::min(band.k_lo, h);
      const Index top = std::min(band.k_hi, h - 1);
      std::fill(a, a + lo, Complex(0, 0));
      std::fill(b, b + lo, Complex(0, 0));
      for (Index k = band.k_lo; k <= top; ++k) {
        const Complex y = spectrum[k] * f[k - band.k_lo];
        a[k] = y;
        b[k] = detail::multiply(y, w[k]);
      }
      std::fill(a + std::max(top + 1, lo), a + h, Complex(0, 0));
      std::fill(b + std::max(top + 1, lo), b + h, Complex(0, 0));
      if (band.k_hi >= h) add(h, spectrum[h] * f[h - band.k_lo]);  // the Nyquist bin
      return;
    }
    for (Index k = band.k_lo; k <= band.k_hi; ++k) {
      const Complex y = spectrum[k] * f[k - band.k_lo] * phase;
      add(k, y);
      if (k != 0 && 2 * k != m) add(m - k, std::conj(y));
    }
  }

  /// The spectrum X_k, k = 0 … M/2, of the padded signal in `real` (which it overwrites).
  void forward_fft(Scalar* real, Complex* spectrum) const {
    if (!bank->half) {
      F::execute_r2c(bank->forward, real, detail::as_fftw(spectrum));
      return;
    }
    detail::pack_conjugate(real, m);
    auto* packed = reinterpret_cast<Complex*>(real);
    F::execute_c2c(bank->inverse[bank->half_slot].second, detail::as_fftw(packed), detail::as_fftw(packed));
    detail::real_spectrum_from_half(packed, bank->twiddles->data(), m, spectrum);
  }

  /// Runs the transform of `x`, calling consume(j, samples, scratch) for every scale j (Samples: W at
  /// every decimation-th padded position), with scratch an array of M + 8 values the call may use.
  /// Scales are shared among the threads; consume must only write data belonging to scale j.
  template <class Consume>
  void execute(const Scalar* x, bool multirate, Consume&& consume) const {
    const auto untouched = [](auto*, std::size_t) {};
    auto real = bank->signal_pool.acquire(static_cast<std::size_t>(m), untouched);
    auto spectrum = bank->spectrum_pool.acquire(static_cast<std::size_t>(m / 2 + 1), untouched);
    fill_padded(x, real.data());
    forward_fft(real.data(), spectrum.data());

    const auto scale_count = static_cast<Index>(bank->bands.size());
    const auto work = [&](Index first, Index step) {
      auto z = bank->product_pool.acquire(static_cast<std::size_t>(m),
                                    [](Complex* p, std::size_t count) { std::fill(p, p + count, Complex(0, 0)); });
      z.keep(false);  // until it is all zero again
      // z[dirty, M) is zero; clear() zeroes the rest when a use needs z all zero (the products
      // folded with +=); the analytic full-rate products write every value and need no clearing.
      Index dirty = 0;
      const auto clear = [&] {
        std::fill(z.data(), z.data() + dirty, Complex(0, 0));
        dirty = 0;
      };
      auto scratch = bank->scratch_pool.acquire(static_cast<std::size_t>(m + 8), untouched);
      for (Index j = first; j < scale_count; j += step) {
        const Band& band = bank->bands[static_cast<std::size_t>(j)];
        const Index decimation = multirate ? band.decimation : 1;
        if (decimation == 1 && bank->half) {
          const auto plan = bank->inverse[bank->half_slot].second;
          if (!analytic) clear();
          fill_split(band, spectrum.data(), z.data());
          dirty = m;
          F::execute_c2c(plan, detail::as_fftw(z.data()), detail::as_fftw(z.data()));
          F::execute_c2c(plan, detail::as_fftw(z.data() + m / 2), detail::as_fftw(z.data() + m / 2));
          consume(j, Samples{z.data(), 1, m, m / 2}, scratch.data());
          continue;
        }
        const Index length = m / decimation;
        const auto plan = bank->inverse[decimation == 1 ? bank->full_slot : band.plan_slot].second;
        clear();
        fill_product(band, spectrum.data(), length, z.data());
        F::execute_c2c(plan, detail::as_fftw(z.data()), detail::as_fftw(z.data()));
        consume(j, Samples{z.data(), decimation, length, 0}, scratch.data());
        dirty = length;  // the in-place FFT filled all of it
      }
      clear();
      z.keep(true);
    };
    Index threads = options.threads == 0 ? static_cast<Index>(std::max(1u, std::thread::hardware_concurrency()))
                                         : options.threads;
    threads = std::min(threads, scale_count);
    if (threads <= 1) {
      work(0, 1);
      return;
    }
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads - 1));
    for (Index t = 1; t < threads; ++t) pool.emplace_back(work, t, threads);
    work(0, threads);
    for (auto& thread : pool) thread.join();
  }
};

template <class Scalar>
Cwt<Scalar>::Impl::Impl(Index signal_length, const Eigen::Ref<const Vector>& scales_in, const CwtOptions& opts,
                        std::shared_ptr<Bank> donor)
    : n(signal_length), options(opts), scales(scales_in) {
  validate();
  const Wavelet& wavelet = options.wavelet;
  analytic = wavelet.analytic();
  frequencies = frequencies_of(wavelet, scales);

  plan_padding();

  // Constant phase of ψ̂*: the DOG spectrum is −i^m |ψ̂| for ω > 0.
  const std::complex<double> at_peak = wavelet.fourier(wavelet.peak_frequency(), options.normalization);
  const std::complex<double> ph = std::conj(at_peak / std::abs(at_peak));
  phase = Complex(static_cast<Scalar>(ph.real()), static_cast<Scalar>(ph.imag()));

  if (donor && donor->m == m) bank = std::move(donor);
  else build_bank(ph);
}

template <class Scalar>
void Cwt<Scalar>::Impl::validate() const {
  constexpr const char* where = "phm::cwt::Cwt";
  PHM_CHECK(n >= 1, where, "signal_length must be >= 1, got ", n);
  PHM_CHECK(n <= (Index{1} << 28), where, "signal_length ", n, " is too large (at most 2^28 samples)");
  PHM_CHECK(scales.size() >= 1, where, "scales must not be empty");
  const double fs = options.sampling_rate;
  PHM_CHECK(std::isfinite(fs) && fs > 0.0, where, "options.sampling_rate must be finite and > 0 Hz, got ", fs);
  PHM_CHECK(std::isfinite(options.pad_efolding_times) && options.pad_efolding_times >= 0.0, where,
            "options.pad_efolding_times must be finite and >= 0, got ", options.pad_efolding_times);
  PHM_CHECK(options.band_tolerance > 0.0 && options.band_tolerance < 1e-3, where,
            "options.band_tolerance must be in (0, 1e-3), got ", options.band_tolerance);
  PHM_CHECK(std::isfinite(options.multirate_oversampling) && options.multirate_oversampling >= 1.0, where,
            "options.multirate_oversampling must be finite and >= 1, got ", options.multirate_oversampling);
  const Index multiple = options.fft_length_multiple;
  PHM_CHECK(multiple >= 1 && multiple <= (Index{1} << 24) && (multiple & (multiple - 1)) == 0, where,
            "options.fft_length_multiple must be a power of two in [1, 2^24], got ", multiple);
  PHM_CHECK(multiple == 1 || options.padding != Padding::periodic, where,
            "options.fft_length_multiple must be 1 with periodic padding (M = N), got ", multiple);
  PHM_CHECK(options.threads >= 0, where, "options.threads must be >= 0 (0 = hardware), got ", options.threads);
  const Wavelet& wavelet = options.wavelet;
  const double min_scale = wavelet.peak_frequency() / (std::numbers::pi * fs);  // peak at Nyquist
  for (Index j = 0; j < scales.size(); ++j) {
    PHM_CHECK(std::isfinite(scales[j]) && scales[j] > 0.0, where, "scales[", j, "] must be finite and > 0 s, got ",
              scales[j]);
    PHM_CHECK(scales[j] >= min_scale * (1.0 - 1e-12), where, "scales[", j, "] = ", scales[j],
              " s has its peak frequency ", scale_to_frequency(wavelet, scales[j]), " Hz above the Nyquist frequency ",
              0.5 * fs, " Hz (smallest scale ", min_scale, " s)");
  }
}

template <class Scalar>
void Cwt<Scalar>::Impl::plan_padding() {
  constexpr const char* where = "phm::cwt::Cwt";
  const double fs = options.sampling_rate;
  const Wavelet& wavelet = options.wavelet;
  const double s_max = scales.maxCoeff();
  if (options.padding == Padding::periodic) {
    pad = 0;
    m = n;
  } else {
    const double p = std::ceil(options.pad_efolding_times * wavelet.coi_factor() * s_max * fs);
    PHM_CHECK(p < 1e9, where, "padding of ", p, " samples is too large (largest scale ", s_max, " s)");
    // A wavelet much longer than the signal measures mostly padding and costs memory in
    // proportion to its length: refuse more than 16 signal lengths (+ 4096 samples) of it.
    const double p_limit = 16.0 * static_cast<double>(n) + 4096.0;
    const double f_lowest = scale_to_frequency(wavelet, s_max);
    PHM_CHECK(p <= p_limit, where, "the lowest frequency ", f_lowest, " Hz needs a wavelet of ", p,
              " samples, more than 16 times the signal (", n, " samples); use a lowest frequency of at least ",
              f_lowest * p / p_limit, " Hz or a longer signal");
    pad = static_cast<Index>(p);
    m = efficient_fft_length(n + 2 * pad);
    // Efficient lengths are m·2^k with m <= 15, so a multiple of a power of two is near.
    while (m % options.fft_length_multiple != 0) m = efficient_fft_length(m + 1);
  }
  PHM_CHECK(m <= std::numeric_limits<int>::max(), where, "FFT length ", m, " exceeds FFTW's int range");
}

template <class Scalar>
void Cwt<Scalar>::Impl::fill_coi() const {
  coi.resize(n);
  if (options.padding == Padding::periodic) {
    coi.setConstant(std::numeric_limits<double>::infinity());
  } else {
    const double per_sample = options.sampling_rate * options.wavelet.coi_factor();  // one virtual call
    for (Index i = 0; i < n; ++i) coi[i] = static_cast<double>(std::min(i, n - 1 - i)) / per_sample;
  }
}

template <class Scalar>
void Cwt<Scalar>::Impl::build_bank(std::complex<double> ph) {
  constexpr const char* where = "phm::cwt::Cwt";
  bank = std::make_shared<Bank>(m);
  auto& bands = bank->bands;
  const unsigned flags = options.planner == PlannerEffort::measure ? FFTW_MEASURE : FFTW_ESTIMATE;
  std::lock_guard<std::mutex> lock(detail::fftw_planner_mutex());
  bank->half = detail::uses_half_length(m);
  if (bank->half) {
    bank->half_slot = bank->plan_for(m / 2, flags);
    bank->twiddles = std::make_unique<AlignedArray<Complex, Scalar>>(static_cast<std::size_t>(m / 2));
    detail::half_length_twiddles(m, bank->twiddles->data());
  } else {
    AlignedArray<Scalar, Scalar> in(static_cast<std::size_t>(m));
    AlignedArray<Complex, Scalar> out(static_cast<std::size_t>(m / 2 + 1));
    bank->forward = F::plan_r2c(static_cast<int>(m), in.data(), detail::as_fftw(out.data()), flags);
    if (bank->forward == nullptr)
      phm::detail::raise<runtime_error>(where, ": FFTW could not plan a forward FFT of length ", m);
    bank->full_slot = bank->plan_for(m, flags);
  }
  const Wavelet::Band stored = options.wavelet.band(options.band_tolerance);
  const double bins_per_u = static_cast<double>(m) / (2.0 * std::numbers::pi * options.sampling_rate);  // k = u·M/(2π s f_s)
  const double nyquist_bin = static_cast<double>(m / 2);
  bands.resize(static_cast<std::size_t>(scales.size()));
  std::size_t total = 0;
  for (Index j = 0; j < scales.size(); ++j) {
    Band& band = bands[static_cast<std::size_t>(j)];
    const double per_unit = bins_per_u / scales[j];
    band.k_lo = static_cast<Index>(std::max(0.0, std::ceil(stored.lo * per_unit)));
    band.k_hi = static_cast<Index>(std::min(nyquist_bin, std::floor(stored.hi * per_unit)));
    total += static_cast<std::size_t>(std::max<Index>(0, band.k_hi - band.k_lo + 1));
    // Multi-rate decimation: the wanted factor (a property of the scale, not of M), as far as
    // M divides by it.
    const Index wanted = multirate_decimation(scales[j], options);
    Index d = 1;
    while (2 * d <= wanted && m % (2 * d) == 0) d *= 2;
    band.decimation = d;
    band.plan_slot = d == 1 && bank->half ? bank->half_slot : bank->plan_for(m / d, flags);
  }
  // One array for all filters (one allocation, huge pages when large).
  bank->filters = std::make_unique<AlignedArray<Scalar, Scalar>>(total);
  Scalar* next = bank->filters->data();
  std::vector<Scalar*> writable;  // band.filter, writable while the bank is built
  for (Band& band : bands) {
    band.filter = next;
    writable.push_back(next);
    next += std::max<Index>(0, band.k_hi - band.k_lo + 1);
  }
  // Largest scale first, so that the scale one octave up (twice as large) is done before a scale
  // that can reuse it (fill_filter).
  std::vector<Index> order(static_cast<std::size_t>(scales.size()));
  for (Index j = 0; j < scales.size(); ++j) order[static_cast<std::size_t>(j)] = j;
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return scales[a] > scales[b]; });
  std::map<double, Index> done;  // scale -> index, of the filters filled so far
  for (const Index j : order) {
    const auto twice = done.find(2.0 * scales[j]);
    const Band* octave = twice == done.end() ? nullptr : &bands[static_cast<std::size_t>(twice->second)];
    fill_filter(bands[static_cast<std::size_t>(j)], bins_per_u / scales[j], scales[j], ph, octave,
                writable[static_cast<std::size_t>(j)]);
    done.emplace(scales[j], j);
  }
}

template <class Scalar>
void Cwt<Scalar>::Impl::fill_filter(const Band& band, double per_unit, double s, std::complex<double> ph,
                                    const Band* octave, Scalar* filter) const {
  const bool l2 = options.normalization == Normalization::l2;
  const double norm = (l2 ? std::sqrt(2.0 * std::numbers::pi * s * options.sampling_rate) : 1.0) / static_cast<double>(m);
  // Under L1 the factor is 1/M for every scale, and for the scale s' = 2s (exactly) bin k/2 has
  // u' = (k/2)/(per_unit/2) = k/per_unit bit for bit, so its stored value is what bin k would compute:
  // copied, not re-evaluated (half the bins of every scale with a scale one octave up).
  const Band* reuse = l2 ? nullptr : octave;
  for (Index k = band.k_lo; k <= band.k_hi; ++k) {
    if (reuse && k % 2 == 0 && 2 * k != m && k / 2 >= reuse->k_lo && k / 2 <= reuse->k_hi) {
      filter[k - band.k_lo] = reuse->filter[k / 2 - reuse->k_lo];
      continue;
    }
    const std::complex<double> v = options.wavelet.fourier(static_cast<double>(k) / per_unit, options.normalization);
    // |v|: hypot(x, 0) is |x| exactly (C Annex F), and the built-in analytic wavelets are real.
    double value = (v.imag() == 0.0 ? std::abs(v.real()) : std::abs(v)) * norm;
    if (2 * k == m) {
      // Nyquist bin: the mean of ψ̂*(+π) and ψ̂*(−π) (analytic: half; DOG: the real part).
      value *= analytic ? 0.5 : std::abs(ph.real());
    }
    filter[k - band.k_lo] = static_cast<Scalar>(value);
  }
}

template <class Scalar>
Cwt<Scalar>::Cwt(Index signal_length, const Eigen::Ref<const Vector>& scales, const CwtOptions& options)
    : impl_(std::make_unique<Impl>(signal_length, scales, options)) {}

template <class Scalar>
Cwt<Scalar> Cwt<Scalar>::from_frequency_range(Index signal_length, double fmin, double fmax, double voices,
                                              const CwtOptions& options) {
  return Cwt(signal_length,
             scales_from_frequency_range(options.wavelet, fmin, fmax, voices, options.sampling_rate), options);
}

template <class Scalar>
Cwt<Scalar>::Cwt(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

template <class Scalar>
Cwt<Scalar> Cwt<Scalar>::for_length(Index signal_length) const {
  return Cwt(std::make_unique<Impl>(signal_length, impl_->scales, impl_->options, impl_->bank));
}

template <class Scalar>
Cwt<Scalar>::~Cwt() = default;
template <class Scalar>
Cwt<Scalar>::Cwt(Cwt&&) noexcept = default;
template <class Scalar>
Cwt<Scalar>& Cwt<Scalar>::operator=(Cwt&&) noexcept = default;

template <class Scalar>
Index Cwt<Scalar>::signal_length() const noexcept { return impl_->n; }
template <class Scalar>
Index Cwt<Scalar>::scale_count() const noexcept { return impl_->scales.size(); }
template <class Scalar>
Index Cwt<Scalar>::fft_length() const noexcept { return impl_->m; }
template <class Scalar>
Index Cwt<Scalar>::pad_left() const noexcept { return impl_->pad; }
template <class Scalar>
const Vector& Cwt<Scalar>::scales() const noexcept { return impl_->scales; }
template <class Scalar>
const Vector& Cwt<Scalar>::frequencies() const noexcept { return impl_->frequencies; }
template <class Scalar>
const Vector& Cwt<Scalar>::coi() const { return impl_->cone_of_influence(); }
template <class Scalar>
const CwtOptions& Cwt<Scalar>::options() const noexcept { return impl_->options; }

template <class Scalar>
Vector Cwt<Scalar>::fourier_periods() const {
  return impl_->scales * impl_->options.wavelet.fourier_factor();
}

template <class Scalar>
Index Cwt<Scalar>::multirate_length(Index j) const {
  PHM_CHECK(j >= 0 && j < scale_count(), "phm::cwt::Cwt::multirate_length", "scale index ", j, " out of range [0, ",
            scale_count(), ")");
  return impl_->m / impl_->bank->bands[static_cast<std::size_t>(j)].decimation;
}

template <class Scalar>
Scalogram<Scalar> Cwt<Scalar>::transform(const Eigen::Ref<const VectorX<Scalar>>& signal) const {
  Scalogram<Scalar> result;
  transform_into(signal, result);
  return result;
}

template <class Scalar>
void Cwt<Scalar>::transform_into(const Eigen::Ref<const VectorX<Scalar>>& signal, Scalogram<Scalar>& result) const {
  const Impl& im = *impl_;
  im.check_signal(signal, "phm::cwt::Cwt::transform");
  result.coefficients.resize(im.n, scale_count());
  result.scales = im.scales;
  result.frequencies = im.frequencies;
  result.coi = im.cone_of_influence();
  im.execute(signal.data(), false, [&](Index j, const typename Impl::Samples& w, Scalar*) {
    w.copy(im.pad, im.n, result.coefficients.col(j).data());
  });
}

template <class Scalar>
MatrixX<Scalar> Cwt<Scalar>::magnitude(const Eigen::Ref<const VectorX<Scalar>>& signal) const {
  const Impl& im = *impl_;
  im.check_signal(signal, "phm::cwt::Cwt::magnitude");
  MatrixX<Scalar> result(im.n, scale_count());
  im.execute(signal.data(), false, [&](Index j, const typename Impl::Samples& w, Scalar*) {
    w.norms(im.pad, im.n, result.col(j).data());
    result.col(j) = result.col(j).cwiseSqrt();
  });
  return result;
}

template <class Scalar>
std::vector<Scalogram<Scalar>> Cwt<Scalar>::transform_batch(const Eigen::Ref<const MatrixX<Scalar>>& signals) const {
  PHM_CHECK(signals.rows() == impl_->n, "phm::cwt::Cwt::transform_batch", "signals have ", signals.rows(),
            " rows (samples) but the transform was built for ", impl_->n);
  std::vector<Scalogram<Scalar>> out;
  out.reserve(static_cast<std::size_t>(signals.cols()));
  for (Index b = 0; b < signals.cols(); ++b) out.push_back(transform(signals.col(b)));
  return out;
}

template <class Scalar>
Frames<Scalar> Cwt<Scalar>::frames(const Eigen::Ref<const VectorX<Scalar>>& signal, const FrameOptions& options) const {
  constexpr const char* where = "phm::cwt::Cwt::frames";
  const Impl& im = *impl_;
  im.check_signal(signal, where);
  PHM_CHECK(options.window_length >= 1, where, "window_length must be >= 1, got ", options.window_length);
  PHM_CHECK(options.hop >= 1, where, "hop must be >= 1, got ", options.hop);
  PHM_CHECK(options.window_length <= im.n, where, "window_length ", options.window_length,
            " exceeds the signal length ", im.n);
  const Index windows = (im.n - options.window_length) / options.hop + 1;
  const Index wl = options.window_length;

  const auto weights = im.pooling_weights(wl, options.hop, windows, options.multirate);

  Frames<Scalar> result;
  result.values.resize(windows, scale_count());
  result.scales = im.scales;
  result.frequencies = im.frequencies;
  result.window_start.resize(windows);
  for (Index w = 0; w < windows; ++w) result.window_start[w] = w * options.hop;

  im.execute(signal.data(), options.multirate,
             [&](Index j, const typename Impl::Samples& samples, Scalar* g) {
               const auto& wt = weights->at(samples.decimation);
               const Index count = wt.j_max - wt.j_min + 1;
               // In pieces that stay in the L1 cache between the norms and their logs (elementwise:
               // the bytes do not depend on the piece length).
               constexpr Index piece = 2048;
               for (Index c = 0; c < count; c += piece) {
                 samples.norms(wt.j_min + c, std::min(piece, count - c), g + c);
                 log1p_sqrt_inplace(g + c, std::min(piece, count - c));
               }
               Impl::pool(wt, g, windows, result.values.col(j).data());
             });
  return result;
}

template class Cwt<double>;
template class Cwt<float>;

}  // namespace phm::cwt
