// Private to src/gmm: the blocked log-density kernel shared by scoring and EM.
#ifndef PHM_SRC_GMM_KERNEL_HPP
#define PHM_SRC_GMM_KERNEL_HPP

#include <phm/gmm/gaussian_mixture.hpp>

#include "mixture_access.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

namespace phm::gmm::detail {

/// True when no entry of X is NaN or ±inf (IEEE 754 binary64: all exponent bits set). A bit test
/// OR-ed over each column vectorises, where std::isfinite per element through an expression
/// iterator does not; it reads X once at memory speed.
[[nodiscard]] inline bool all_finite(const Eigen::Ref<const Matrix>& X) noexcept {
  constexpr std::uint64_t exponent = 0x7FF0000000000000ULL;
  std::uint64_t bad = 0;
  for (Index j = 0; j < X.cols(); ++j) {
    const double* p = X.col(j).data();
    for (Index i = 0; i < X.rows(); ++i) bad |= static_cast<std::uint64_t>((std::bit_cast<std::uint64_t>(p[i]) & exponent) == exponent);
  }
  return bad == 0;
}

/// Rows per block: the block's centred data (B x d) stays in L1/L2 for d up to ~16.
inline constexpr Index block_rows = 256;

[[nodiscard]] inline Index n_blocks(Index n) noexcept { return (n + block_rows - 1) / block_rows; }

[[nodiscard]] inline unsigned resolve_threads(unsigned threads) noexcept {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  return threads;
}

/// Number of workers parallel_blocks() will use.
[[nodiscard]] inline Index n_workers(Index blocks, unsigned threads) noexcept {
  return std::max<Index>(1, std::min<Index>(static_cast<Index>(threads), blocks));
}

/// Run fn(worker, block) for every block in [0, blocks): contiguous ranges on n_workers() threads.
/// Each block's work is independent, so the outcome never depends on the thread count.
template <class Fn>
void parallel_blocks(Index blocks, unsigned threads, Fn&& fn) {
  const Index t = n_workers(blocks, threads);
  if (t <= 1) {
    for (Index b = 0; b < blocks; ++b) fn(Index{0}, b);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(t - 1));
  auto range = [&](Index i) {
    const Index lo = blocks * i / t, hi = blocks * (i + 1) / t;
    for (Index b = lo; b < hi; ++b) fn(i, b);
  };
  for (Index i = 1; i < t; ++i) pool.emplace_back(range, i);
  range(0);
  for (auto& th : pool) th.join();
}

/// Centred block D (column-major B x d, leading dimension B) of rows [start, start+B) minus mean.
inline void centre_block(const double* X, Index ldx, Index start, Index B, Index d, const double* mean_row,
                         Index mean_stride, double* __restrict D) {
  for (Index j = 0; j < d; ++j) {
    const double* __restrict x = X + j * ldx + start;
    const double m = mean_row[j * mean_stride];
    double* __restrict out = D + j * B;
    for (Index i = 0; i < B; ++i) out[i] = x[i] - m;
  }
}

/// q_i = ‖(x_i − μ)ᵀ U‖² for an upper-triangular U (U Uᵀ = Σ⁻¹), from the centred block D;
/// any dimension (the fallback of quad_full_fixed).
inline void quad_full_dynamic(const double* __restrict D, Index B, Index d, const Matrix& U, double* __restrict t,
                              double* __restrict q) {
  for (Index i = 0; i < B; ++i) q[i] = 0.0;
  for (Index j = 0; j < d; ++j) {
    const double u0 = U(0, j);
    for (Index i = 0; i < B; ++i) t[i] = D[i] * u0;
    for (Index l = 1; l <= j; ++l) {
      const double u = U(l, j);
      const double* __restrict Dl = D + l * B;
      for (Index i = 0; i < B; ++i) t[i] += Dl[i] * u;
    }
    for (Index i = 0; i < B; ++i) q[i] += t[i] * t[i];
  }
}

/// The same for a compile-time dimension: rows are taken eight at a time and the partial
/// products stay in registers (half the loads and no stores of the dynamic version).
template <int Dim>
void quad_full_fixed(const double* __restrict D, Index B, const double* __restrict U, double* __restrict q) {
  constexpr int R = 8;
  Index i = 0;
  for (; i + R <= B; i += R) {
    double qa[R] = {};
    for (int j = 0; j < Dim; ++j) {
      double a[R];
      const double* __restrict Uj = U + j * Dim;
      for (int r = 0; r < R; ++r) a[r] = D[i + r] * Uj[0];
      for (int l = 1; l <= j; ++l) {
        const double u = Uj[l];
        const double* __restrict Dl = D + l * B + i;
        for (int r = 0; r < R; ++r) a[r] += Dl[r] * u;
      }
      for (int r = 0; r < R; ++r) qa[r] += a[r] * a[r];
    }
    for (int r = 0; r < R; ++r) q[i + r] = qa[r];
  }
  for (; i < B; ++i) {
    double qi = 0.0;
    for (int j = 0; j < Dim; ++j) {
      double a = 0.0;
      for (int l = 0; l <= j; ++l) a += D[l * B + i] * U[j * Dim + l];
      qi += a * a;
    }
    q[i] = qi;
  }
}

inline void quad_full(const double* __restrict D, Index B, Index d, const Matrix& U, double* __restrict t,
                      double* __restrict q) {
  switch (d) {
    case 1: return quad_full_fixed<1>(D, B, U.data(), q);
    case 2: return quad_full_fixed<2>(D, B, U.data(), q);
    case 3: return quad_full_fixed<3>(D, B, U.data(), q);
    case 4: return quad_full_fixed<4>(D, B, U.data(), q);
    case 5: return quad_full_fixed<5>(D, B, U.data(), q);
    case 6: return quad_full_fixed<6>(D, B, U.data(), q);
    case 7: return quad_full_fixed<7>(D, B, U.data(), q);
    case 8: return quad_full_fixed<8>(D, B, U.data(), q);
    case 9: return quad_full_fixed<9>(D, B, U.data(), q);
    case 10: return quad_full_fixed<10>(D, B, U.data(), q);
    case 11: return quad_full_fixed<11>(D, B, U.data(), q);
    case 12: return quad_full_fixed<12>(D, B, U.data(), q);
    default: return quad_full_dynamic(D, B, d, U, t, q);
  }
}

/// q_i = Σ_j (D_ij / σ_j)² for diagonal / spherical components (inv_sd: 1/σ_j, stride `stride`).
inline void quad_diag(const double* __restrict D, Index B, Index d, const double* inv_sd, Index stride,
                      double* __restrict q) {
  for (Index i = 0; i < B; ++i) q[i] = 0.0;
  for (Index j = 0; j < d; ++j) {
    const double p = inv_sd[j * stride];
    const double* __restrict Dj = D + j * B;
    for (Index i = 0; i < B; ++i) {
      const double y = Dj[i] * p;
      q[i] += y * y;
    }
  }
}

/// Scratch buffers of one block evaluation.
struct BlockScratch {
  std::vector<double> D, t;  // D: one centred B x d block per component (kept for the M-step)
  void ensure(Index d, Index K = 1) {
    D.resize(static_cast<std::size_t>(block_rows * d * K));
    t.resize(static_cast<std::size_t>(block_rows));
  }
};

/// out(:, k) = log π_k + log N(x; μ_k, Σ_k) (or the squared Mahalanobis distance when
/// `mahalanobis`) for the rows [start, start+B); out is column-major B x K with leading dim B.
/// With `keep_centred`, the centred block of component k stays at s.D.data() + k·B·d
/// (s.ensure(d, K) first); otherwise one buffer is reused.
inline void block_log_prob(const GaussianMixture& m, const double* X, Index ldx, Index start, Index B,
                           BlockScratch& s, double* out, bool mahalanobis = false, bool keep_centred = false) {
  const Index d = m.n_features(), K = m.n_components();
  const Matrix& means = m.means();
  const auto type = m.covariance_type();
  const Vector& c = MixtureAccess::log_constants(m);
  for (Index k = 0; k < K; ++k) {
    double* D = s.D.data() + (keep_centred ? k * B * d : 0);
    centre_block(X, ldx, start, B, d, means.data() + k, means.outerStride(), D);
    double* q = out + k * B;
    if (type == CovarianceType::full || type == CovarianceType::tied) {
      const Matrix& U = MixtureAccess::precision_factors(m)[type == CovarianceType::tied ? 0 : static_cast<std::size_t>(k)];
      quad_full(D, B, d, U, s.t.data(), q);
    } else {
      const Matrix& p = MixtureAccess::inverse_sd(m);
      quad_diag(D, B, d, p.data() + k, p.outerStride(), q);
    }
    if (!mahalanobis) {
      const double ck = c[k];
      for (Index i = 0; i < B; ++i) q[i] = ck - 0.5 * q[i];
    }
  }
}

/// Row-wise log-sum-exp of the B x K block `lp`; when `resp` is given, also the
/// responsibilities exp(lp − lse) (column-major B x K).
inline void block_log_sum_exp(const double* lp, Index B, Index K, double* lse, double* resp) {
  for (Index i = 0; i < B; ++i) {
    double mx = lp[i];
    for (Index k = 1; k < K; ++k) mx = std::max(mx, lp[i + k * B]);
    if (!std::isfinite(mx)) {  // every component gives density 0 (or a NaN slipped in)
      lse[i] = mx;
      if (resp)
        for (Index k = 0; k < K; ++k) resp[i + k * B] = 1.0 / static_cast<double>(K);
      continue;
    }
    // Terms more than 50 below the maximum (e^-50 ≈ 2e-22) cannot change the sum in double
    // precision; the maximum's own term is exactly 1. Both skip an exp().
    double sum = 0.0;
    if (resp) {
      for (Index k = 0; k < K; ++k) {
        const double z = lp[i + k * B] - mx;
        const double e = z == 0.0 ? 1.0 : (z < -50.0 ? 0.0 : std::exp(z));
        resp[i + k * B] = e;
        sum += e;
      }
      const double inv = 1.0 / sum;
      for (Index k = 0; k < K; ++k) resp[i + k * B] *= inv;
    } else {
      for (Index k = 0; k < K; ++k) {
        const double z = lp[i + k * B] - mx;
        sum += z == 0.0 ? 1.0 : (z < -50.0 ? 0.0 : std::exp(z));
      }
    }
    lse[i] = mx + std::log(sum);
  }
}

}  // namespace phm::gmm::detail

#endif  // PHM_SRC_GMM_KERNEL_HPP
