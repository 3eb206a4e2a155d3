// phm::gmm::fit — EM for Gaussian mixtures (scikit-learn 1.2 semantics, centred accumulation).
#include <phm/gmm/em.hpp>

#include "detail/kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace phm::gmm {

std::string_view to_string(InitMethod method) noexcept {
  switch (method) {
    case InitMethod::kmeans: return "kmeans";
    case InitMethod::kmeans_plus_plus: return "k-means++";
    case InitMethod::random: return "random";
    case InitMethod::random_from_data: return "random_from_data";
    case InitMethod::user: return "user";
  }
  return "kmeans";
}

InitMethod parse_init_method(std::string_view name) {
  if (name == "kmeans") return InitMethod::kmeans;
  if (name == "k-means++" || name == "kmeans++") return InitMethod::kmeans_plus_plus;
  if (name == "random") return InitMethod::random;
  if (name == "random_from_data") return InitMethod::random_from_data;
  if (name == "user") return InitMethod::user;
  phm::detail::raise<invalid_argument>("phm::gmm::parse_init_method: unknown init method \"", name,
                                  "\" (expected kmeans, k-means++, random, random_from_data or user)");
}

std::string_view to_string(FitStatus status) noexcept {
  switch (status) {
    case FitStatus::converged: return "converged";
    case FitStatus::max_iter_reached: return "max_iter_reached";
    case FitStatus::collapsed: return "collapsed";
  }
  return "max_iter_reached";
}

namespace {

constexpr double eps10 = 10.0 * std::numeric_limits<double>::epsilon();  // scikit-learn's n_k guard
constexpr double neg_inf = -std::numeric_limits<double>::infinity();

using ConstRef = Eigen::Ref<const Matrix>;

// ---- Parameters from responsibilities (exact two-pass, centred) ------------------------

/// Fills `out`; returns the first component with a non-positive-definite covariance, or −1.
Index estimate_into(const ConstRef& X, const Vector& w, const ConstRef& resp, CovarianceType type, double reg,
                    GaussianMixture& out, Vector* nk_out = nullptr) {
  const Index N = X.rows(), d = X.cols(), K = resp.cols();
  Matrix rw = resp.array().colwise() * w.array();  // N x K weighted responsibilities
  Vector nk = rw.colwise().sum().transpose();
  nk.array() += eps10;
  Matrix means = (rw.transpose() * X).array().colwise() / nk.array();
  std::vector<Matrix> cov;
  Matrix D(N, d);
  switch (type) {
    case CovarianceType::full:
      for (Index k = 0; k < K; ++k) {
        D = X.rowwise() - means.row(k);
        Matrix C = (D.array().colwise() * rw.col(k).array()).matrix().transpose() * D / nk[k];
        C = 0.5 * (C + C.transpose());
        C.diagonal().array() += reg;
        cov.push_back(std::move(C));
      }
      break;
    case CovarianceType::tied: {
      Matrix C = Matrix::Zero(d, d);
      for (Index k = 0; k < K; ++k) {
        D = X.rowwise() - means.row(k);
        C.noalias() += (D.array().colwise() * rw.col(k).array()).matrix().transpose() * D;
      }
      C /= nk.sum();
      C = 0.5 * (C + C.transpose());
      C.diagonal().array() += reg;
      cov.push_back(std::move(C));
      break;
    }
    case CovarianceType::diag:
    case CovarianceType::spherical: {
      Matrix V(K, d);
      for (Index k = 0; k < K; ++k) {
        D = X.rowwise() - means.row(k);
        V.row(k) = (D.array().square().colwise() * rw.col(k).array()).colwise().sum() / nk[k];
      }
      V.array() += reg;
      if (type == CovarianceType::diag)
        cov.push_back(std::move(V));
      else
        cov.push_back(Matrix(V.rowwise().mean()));
      break;
    }
  }
  Vector weights = nk / nk.sum();
  if (nk_out) *nk_out = nk;
  return detail::MixtureAccess::assign(out, type, std::move(weights), std::move(means), std::move(cov));
}

[[noreturn]] void raise_singular(const char* where, Index k, double nk, CovarianceType type, double reg) {
  phm::detail::raise<invalid_argument>(where, ": the initial covariance of component ", k, " (weight sum n_k = ", nk,
                                  ", covariance_type ", to_string(type), ", reg_covar ", reg,
                                  ") is not positive definite: the data are degenerate for this model (collapsed or "
                                  "duplicated samples, a constant feature); increase reg_covar or reduce n_components");
}

// ---- k-means initialisation ------------------------------------------------------------

[[nodiscard]] double sq_dist(const ConstRef& X, Index n, const Matrix& C, Index k) {
  return (X.row(n) - C.row(k)).squaredNorm();
}

[[nodiscard]] Index weighted_draw(const Vector& p, double total, Rng& rng) {
  const double u = uniform01(rng) * total;
  double acc = 0.0;
  Index last_positive = -1;
  for (Index i = 0; i < p.size(); ++i) {
    if (p[i] > 0) last_positive = i;
    acc += p[i];
    if (u < acc && p[i] > 0) return i;
  }
  return last_positive;
}

/// Greedy k-means++ (Arthur & Vassilvitskii 2007; 2 + ⌊ln K⌋ local trials as in scikit-learn),
/// probabilities proportional to weight × squared distance.
[[nodiscard]] Matrix kmeans_plus_plus(const ConstRef& X, const Vector& w, Index K, Rng& rng) {
  const Index N = X.rows(), d = X.cols();
  Matrix C(K, d);
  const Index trials = 2 + static_cast<Index>(std::log(static_cast<double>(K)));
  C.row(0) = X.row(weighted_draw(w, w.sum(), rng));
  Vector closest(N);
  for (Index n = 0; n < N; ++n) closest[n] = sq_dist(X, n, C, 0);
  Vector cand(N), best_d(N);
  for (Index c = 1; c < K; ++c) {
    Vector p = closest.cwiseProduct(w);
    const double total = p.sum();
    Index best = -1;
    double best_pot = std::numeric_limits<double>::infinity();
    for (Index t = 0; t < trials; ++t) {
      const Index i = total > 0 ? weighted_draw(p, total, rng) : static_cast<Index>(uniform_index(rng, static_cast<std::uint64_t>(N)));
      double pot = 0.0;
      for (Index n = 0; n < N; ++n) {
        cand[n] = std::min(closest[n], (X.row(n) - X.row(i)).squaredNorm());
        pot += w[n] * cand[n];
      }
      if (pot < best_pot) {
        best_pot = pot;
        best = i;
        best_d = cand;
      }
    }
    C.row(c) = X.row(best);
    closest = best_d;
  }
  return C;
}

[[nodiscard]] std::vector<Index> nearest(const ConstRef& X, const Matrix& C, Vector* dist = nullptr) {
  const Index N = X.rows(), K = C.rows();
  std::vector<Index> labels(static_cast<std::size_t>(N));
  if (dist) dist->resize(N);
  for (Index n = 0; n < N; ++n) {
    Index best = 0;
    double bd = sq_dist(X, n, C, 0);
    for (Index k = 1; k < K; ++k) {
      const double dk = sq_dist(X, n, C, k);
      if (dk < bd) {
        bd = dk;
        best = k;
      }
    }
    labels[static_cast<std::size_t>(n)] = best;
    if (dist) (*dist)[n] = bd;
  }
  return labels;
}

/// Lloyd iterations from centres C (weighted); empty clusters move to the worst-fitted point.
[[nodiscard]] std::vector<Index> lloyd(const ConstRef& X, const Vector& w, Matrix C, Index max_iter, double tol_abs) {
  const Index N = X.rows(), d = X.cols(), K = C.rows();
  Vector dist;
  std::vector<Index> labels = nearest(X, C, &dist);
  for (Index it = 0; it < max_iter; ++it) {
    Matrix S = Matrix::Zero(K, d);
    Vector cnt = Vector::Zero(K);
    for (Index n = 0; n < N; ++n) {
      const Index k = labels[static_cast<std::size_t>(n)];
      S.row(k) += w[n] * X.row(n);
      cnt[k] += w[n];
    }
    Matrix Cn = C;
    for (Index k = 0; k < K; ++k) {
      if (cnt[k] > 0) {
        Cn.row(k) = S.row(k) / cnt[k];
      } else {
        Index far = 0;
        (dist.array() * w.array()).maxCoeff(&far);
        Cn.row(k) = X.row(far);
        dist[far] = 0.0;
      }
    }
    const double shift = (Cn - C).squaredNorm();
    C = Cn;
    labels = nearest(X, C, &dist);
    if (shift <= tol_abs) break;
  }
  return labels;
}

[[nodiscard]] Matrix one_hot(const std::vector<Index>& labels, Index K) {
  Matrix R = Matrix::Zero(static_cast<Index>(labels.size()), K);
  for (std::size_t n = 0; n < labels.size(); ++n) R(static_cast<Index>(n), labels[n]) = 1.0;
  return R;
}

[[nodiscard]] Vector column_variance(const ConstRef& X, const Vector& w) {
  const double W = w.sum();
  const Eigen::RowVectorXd m = (w.transpose() * X) / W;
  return ((X.rowwise() - m).array().square().colwise() * w.array()).colwise().sum().transpose() / W;
}

GaussianMixture initialise(const ConstRef& X, const Vector& w, const FitOptions& o, Rng& rng, const char* where) {
  const Index N = X.rows(), K = o.n_components;
  Matrix resp;
  switch (o.init) {
    case InitMethod::kmeans: {
      const Matrix C = kmeans_plus_plus(X, w, K, rng);
      resp = one_hot(lloyd(X, w, C, o.kmeans_max_iter, 1e-4 * column_variance(X, w).mean()), K);
      break;
    }
    case InitMethod::kmeans_plus_plus: resp = one_hot(nearest(X, kmeans_plus_plus(X, w, K, rng)), K); break;
    case InitMethod::random: {
      resp.resize(N, K);
      for (Index n = 0; n < N; ++n)
        for (Index k = 0; k < K; ++k) resp(n, k) = uniform01(rng);
      resp = resp.array().colwise() / resp.rowwise().sum().array();
      break;
    }
    case InitMethod::random_from_data: {
      std::vector<Index> idx(static_cast<std::size_t>(N));
      for (Index n = 0; n < N; ++n) idx[static_cast<std::size_t>(n)] = n;
      phm::shuffle(idx.begin(), idx.end(), rng);
      Matrix C(K, X.cols());
      for (Index k = 0; k < K; ++k) C.row(k) = X.row(idx[static_cast<std::size_t>(k)]);
      resp = one_hot(nearest(X, C), K);
      break;
    }
    case InitMethod::user: break;
  }
  GaussianMixture m;
  Vector nk;
  const Index bad = estimate_into(X, w, resp, o.covariance_type, o.reg_covar, m, &nk);
  if (bad >= 0) raise_singular(where, bad, nk[bad], o.covariance_type, o.reg_covar);
  return m;
}

// ---- The fused E/M pass ----------------------------------------------------------------

/// Sufficient statistics of one block, shifted by the current means μ_k: with D = x − μ_k,
/// n_k = Σ w r, s_k = Σ w r D, S_k = Σ w r D Dᵀ (only the diagonal for diag/spherical).
struct BlockStats {
  double ll = 0.0;        // Σ w log p(x)
  double worst = 0.0;     // smallest log p(x) in the block
  Index worst_row = -1;
  Vector n;               // K
  Matrix s;               // d x K
  std::vector<Matrix> S;  // K of d x d (full/tied) or one d x K (diag/spherical)
};

struct Workspace {
  detail::BlockScratch scratch;
  Matrix lp, resp, rwD;  // B x K, B x K, B x d
  Vector lse;            // B
};

void block_stats(const GaussianMixture& m, const ConstRef& X, const Vector& w, Index start, Index B, Workspace& ws,
                 BlockStats& st) {
  const Index d = X.cols(), K = m.n_components();
  const bool full = m.covariance_type() == CovarianceType::full || m.covariance_type() == CovarianceType::tied;
  detail::block_log_prob(m, X.data(), X.outerStride(), start, B, ws.scratch, ws.lp.data(), false, true);
  detail::block_log_sum_exp(ws.lp.data(), B, K, ws.lse.data(), ws.resp.data());
  const auto wb = w.segment(start, B);
  st.ll = wb.dot(ws.lse.head(B));
  st.worst_row = start;
  st.worst = ws.lse[0];
  for (Index i = 1; i < B; ++i)
    if (ws.lse[i] < st.worst) {
      st.worst = ws.lse[i];
      st.worst_row = start + i;
    }
  if (!full) st.S[0].setZero();
  Eigen::Map<Matrix> resp(ws.resp.data(), B, K);  // leading dimension B, as the kernel wrote it
  for (Index k = 0; k < K; ++k) {
    auto r = resp.col(k);
    r.array() *= wb.array();
    st.n[k] = r.sum();
    // The E-step's centred block of component k: D = x − μ_k.
    const Eigen::Map<const Matrix> D(ws.scratch.D.data() + k * B * d, B, d);
    st.s.col(k).noalias() = D.transpose() * r;
    Eigen::Map<Matrix> rwD(ws.rwD.data(), B, d);
    rwD = D.array().colwise() * r.array();
    if (full) {
      Matrix& Sk = st.S[static_cast<std::size_t>(k)];
      // Upper triangle by dot products (a GEMM this small spends its time packing, and
      // register-tiled rank updates measured slower here), mirrored.
      for (Index j = 0; j < d; ++j)
        for (Index l = j; l < d; ++l) Sk(j, l) = Sk(l, j) = rwD.col(j).dot(D.col(l));
    } else {
      st.S[0].col(k) = (rwD.array() * D.array()).colwise().sum().transpose();
    }
  }
}

struct EmRun {
  GaussianMixture model;
  RunSummary summary;
  std::vector<double> history;
  Index collapsed = -1;
  std::vector<Index> reseeded;
};

/// Scratch of one EM run: a workspace per worker and the statistics of every block.
struct EmBuffers {
  Index blocks = 0;
  unsigned threads = 1;
  std::vector<Workspace> ws;
  std::vector<BlockStats> stats;
};

EmBuffers make_buffers(Index N, Index d, Index K, bool full, unsigned threads) {
  EmBuffers buf;
  buf.blocks = detail::n_blocks(N);
  buf.threads = N * K * d * d < 2'000'000 ? 1u : threads;
  buf.ws.resize(static_cast<std::size_t>(detail::n_workers(buf.blocks, buf.threads)));
  for (auto& x : buf.ws) {
    x.scratch.ensure(d, K);
    x.lp.resize(detail::block_rows, K);
    x.resp.resize(detail::block_rows, K);
    x.rwD.resize(detail::block_rows, d);
    x.lse.resize(detail::block_rows);
  }
  buf.stats.resize(static_cast<std::size_t>(buf.blocks));
  for (auto& st : buf.stats) {
    st.n.resize(K);
    st.s.resize(d, K);
    if (full)
      st.S.assign(static_cast<std::size_t>(K), Matrix(d, d));
    else
      st.S.assign(1, Matrix(d, K));
  }
  return buf;
}

/// E-step: the shifted sufficient statistics of every block (in parallel), reduced in block
/// order so that the sums are the same whatever the thread count.
BlockStats e_step(const GaussianMixture& m, const ConstRef& X, const Vector& w, EmBuffers& buf) {
  const Index N = X.rows(), d = X.cols(), K = m.n_components();
  detail::parallel_blocks(buf.blocks, buf.threads, [&](Index wk, Index b) {
    const Index s0 = b * detail::block_rows, B = std::min(detail::block_rows, N - s0);
    block_stats(m, X, w, s0, B, buf.ws[static_cast<std::size_t>(wk)], buf.stats[static_cast<std::size_t>(b)]);
  });
  BlockStats total;
  total.worst = std::numeric_limits<double>::infinity();
  total.worst_row = 0;
  total.n = Vector::Zero(K);
  total.s = Matrix::Zero(d, K);
  const auto& first = buf.stats[0].S;
  total.S.assign(first.size(), Matrix::Zero(first[0].rows(), first[0].cols()));
  for (const BlockStats& bs : buf.stats) {
    total.ll += bs.ll;
    if (bs.worst < total.worst) {
      total.worst = bs.worst;
      total.worst_row = bs.worst_row;
    }
    total.n += bs.n;
    total.s += bs.s;
    for (std::size_t i = 0; i < total.S.size(); ++i) total.S[i] += bs.S[i];
  }
  return total;
}

// ---- M-step policies, one per covariance type ------------------------------------------------
// From the shifted statistics: μ' = μ + δ, Σ' = S/n − δδᵀ + reg·I with δ = s/n. Each policy
// returns the stored covariances and flags `cancellation` when a mean moved by far more than
// the spread (the one-pass formula would then lose the covariance to rounding).

/// Σ_k = S_k/n_k − δ_k δ_kᵀ, symmetrised (before regularisation), for full and tied.
Matrix component_covariance(const Matrix& S_k, const Eigen::Ref<const Vector>& delta_k, double nk_k,
                            bool& cancellation) {
  Matrix C = S_k / nk_k - delta_k * delta_k.transpose();
  C = 0.5 * (C + C.transpose());
  if (delta_k.squaredNorm() > 1e4 * std::max(C.trace(), 0.0)) cancellation = true;
  return C;
}

/// K x d variances S/n − δ² + reg, for diag and spherical.
Matrix component_variances(const Matrix& S0, const Matrix& delta, const Vector& nk, double reg, bool& cancellation) {
  Matrix V = (S0.array().rowwise() / nk.transpose().array() - delta.array().square()).transpose();  // K x d
  for (Index k = 0; k < V.rows(); ++k)
    if (delta.col(k).squaredNorm() > 1e4 * std::max(V.row(k).sum(), 0.0)) cancellation = true;
  V.array() += reg;
  return V;
}

/// The K per-component covariances S_k/n_k − δ_k δ_kᵀ (no regularisation), for full and tied.
std::vector<Matrix> component_covariances(const std::vector<Matrix>& S, const Matrix& delta, const Vector& nk,
                                          bool& cancellation) {
  std::vector<Matrix> cov;
  for (Index k = 0; k < nk.size(); ++k)
    cov.push_back(component_covariance(S[static_cast<std::size_t>(k)], delta.col(k), nk[k], cancellation));
  return cov;
}

// The covariance-type policies of the M-step (scikit-learn _estimate_gaussian_covariances_*).
struct FullCovariancePolicy {
  static std::vector<Matrix> covariances(const std::vector<Matrix>& S, const Matrix& delta, const Vector& nk,
                                         double reg, bool& cancellation) {
    std::vector<Matrix> cov = component_covariances(S, delta, nk, cancellation);
    for (Matrix& C : cov) C.diagonal().array() += reg;
    return cov;
  }
};

struct TiedCovariancePolicy {  // Σ = Σ_k n_k C_k / Σ_k n_k
  static std::vector<Matrix> covariances(const std::vector<Matrix>& S, const Matrix& delta, const Vector& nk,
                                         double reg, bool& cancellation) {
    const std::vector<Matrix> cov = component_covariances(S, delta, nk, cancellation);
    Matrix tied_sum = Matrix::Zero(delta.rows(), delta.rows());
    for (Index k = 0; k < nk.size(); ++k) tied_sum += nk[k] * cov[static_cast<std::size_t>(k)];
    tied_sum /= nk.sum();
    tied_sum.diagonal().array() += reg;
    return {std::move(tied_sum)};
  }
};

struct DiagCovariancePolicy {
  static std::vector<Matrix> covariances(const std::vector<Matrix>& S, const Matrix& delta, const Vector& nk,
                                         double reg, bool& cancellation) {
    return {component_variances(S[0], delta, nk, reg, cancellation)};
  }
};

struct SphericalCovariancePolicy {  // σ²_k = mean over the d variances
  static std::vector<Matrix> covariances(const std::vector<Matrix>& S, const Matrix& delta, const Vector& nk,
                                         double reg, bool& cancellation) {
    return {Matrix(component_variances(S[0], delta, nk, reg, cancellation).rowwise().mean())};
  }
};

/// M-step into `next` with `Policy`; falls back to the exact two-pass estimate on cancellation.
/// Returns the first collapsed component or −1.
template <class Policy>
Index m_step(const GaussianMixture& m, const BlockStats& total, const ConstRef& X, const Vector& w, double reg,
             GaussianMixture& next) {
  const CovarianceType type = m.covariance_type();
  Vector nk = total.n.array() + eps10;
  Matrix delta = total.s.array().rowwise() / nk.transpose().array();  // d x K
  Matrix means = m.means() + delta.transpose();
  bool cancellation = false;
  std::vector<Matrix> cov = Policy::covariances(total.S, delta, nk, reg, cancellation);
  // The means moved by far more than the spread: redo this M-step exactly (two passes).
  if (cancellation) return estimate_into(X, w, m.predict_proba(X), type, reg, next);
  return detail::MixtureAccess::assign(next, type, nk / nk.sum(), std::move(means), std::move(cov));
}

Index m_step(const GaussianMixture& m, const BlockStats& total, const ConstRef& X, const Vector& w, double reg,
             GaussianMixture& next) {
  switch (m.covariance_type()) {
    case CovarianceType::tied: return m_step<TiedCovariancePolicy>(m, total, X, w, reg, next);
    case CovarianceType::diag: return m_step<DiagCovariancePolicy>(m, total, X, w, reg, next);
    case CovarianceType::spherical: return m_step<SphericalCovariancePolicy>(m, total, X, w, reg, next);
    case CovarianceType::full:
    default: return m_step<FullCovariancePolicy>(m, total, X, w, reg, next);
  }
}

/// Recovery from a collapse (CollapsePolicy::reseed, not tied, at most 10 per run): put the
/// collapsed component on the worst-explained sample, with the data's diagonal covariance and
/// weight 1/N, then renormalise the weights. Returns the component still collapsed, or −1.
Index reseed_collapsed(Index bad, const ConstRef& X, Index worst_row, const Vector& data_var, const FitOptions& o,
                       GaussianMixture& next, EmRun& run, bool& reseeded_now) {
  const CovarianceType type = next.covariance_type();
  while (bad >= 0 && o.on_collapse == CollapsePolicy::reseed && type != CovarianceType::tied &&
         run.reseeded.size() < 10) {
    Vector wts = next.weights();
    Matrix mu = next.means();
    std::vector<Matrix> cv = next.covariances();
    wts[bad] = 1.0 / static_cast<double>(X.rows());
    wts /= wts.sum();
    mu.row(bad) = X.row(worst_row);
    const Vector v = data_var.array() + o.reg_covar;
    if (type == CovarianceType::full)
      cv[static_cast<std::size_t>(bad)] = v.asDiagonal();
    else if (type == CovarianceType::diag)
      cv[0].row(bad) = v.transpose();
    else
      cv[0](bad, 0) = v.mean();
    run.reseeded.push_back(bad);
    reseeded_now = true;
    bad = detail::MixtureAccess::assign(next, type, std::move(wts), std::move(mu), std::move(cv));
  }
  return bad;
}

/// One EM run from `start` (scikit-learn's inner loop): E-step, M-step, collapse recovery,
/// convergence test |Δ lower bound| < tol (skipped once after a reseed).
EmRun run_em(const ConstRef& X, const Vector& w, GaussianMixture start, const FitOptions& o, unsigned threads,
             const Vector& data_var) {
  const CovarianceType type = start.covariance_type();
  const bool full = type == CovarianceType::full || type == CovarianceType::tied;
  EmBuffers buf = make_buffers(X.rows(), X.cols(), start.n_components(), full, threads);
  const double W = w.sum();

  EmRun run;
  run.model = std::move(start);
  run.summary.status = FitStatus::max_iter_reached;
  double bound = neg_inf;
  bool skip_convergence_test = false;
  for (Index it = 1; it <= o.max_iter; ++it) {
    const double prev = bound;
    const BlockStats total = e_step(run.model, X, w, buf);
    bound = total.ll / W;
    run.history.push_back(bound);
    run.summary.n_iter = it;
    run.summary.lower_bound = bound;
    if (o.progress) o.progress("gmm.em", static_cast<std::size_t>(it), static_cast<std::size_t>(o.max_iter));

    GaussianMixture next;
    bool reseeded_now = false;
    Index bad = m_step(run.model, total, X, w, o.reg_covar, next);
    bad = reseed_collapsed(bad, X, total.worst_row, data_var, o, next, run, reseeded_now);
    if (bad >= 0) {
      run.collapsed = bad;
      run.summary.status = FitStatus::collapsed;
      break;  // run.model keeps the last valid parameters
    }
    run.model = std::move(next);
    if (!skip_convergence_test && std::abs(bound - prev) < o.tol) {
      run.summary.status = FitStatus::converged;
      break;
    }
    skip_convergence_test = reseeded_now;
  }
  if (o.max_iter == 0) run.summary.lower_bound = run.model.score(X);
  return run;
}

void validate(const ConstRef& X, const Vector& w, const FitOptions& o, const char* where) {
  PHM_CHECK(X.rows() > 0 && X.cols() > 0, where, "X must not be empty (got ", X.rows(), " x ", X.cols(), ")");
  check_all_finite(X.reshaped(), where, "X");
  PHM_CHECK(o.n_components >= 1, where, "n_components must be >= 1, got ", o.n_components);
  PHM_CHECK(o.n_components <= X.rows(), where, "n_components (", o.n_components,
            ") must not exceed the number of samples (", X.rows(), ")");
  PHM_CHECK(std::isfinite(o.tol) && o.tol >= 0, where, "tol must be finite and >= 0, got ", o.tol);
  PHM_CHECK(std::isfinite(o.reg_covar) && o.reg_covar >= 0, where, "reg_covar must be finite and >= 0, got ",
            o.reg_covar);
  PHM_CHECK(o.max_iter >= 0, where, "max_iter must be >= 0, got ", o.max_iter);
  PHM_CHECK(o.n_init >= 1, where, "n_init must be >= 1, got ", o.n_init);
  PHM_CHECK(o.kmeans_max_iter >= 0, where, "kmeans_max_iter must be >= 0, got ", o.kmeans_max_iter);
  PHM_CHECK(w.size() == X.rows(), where, "sample_weight has ", w.size(), " entries but X has ", X.rows(), " rows");
  check_all_finite(w, where, "sample_weight");
  PHM_CHECK((w.array() >= 0).all(), where, "sample_weight must be non-negative");
  PHM_CHECK(w.sum() > 0, where, "sample_weight must not be all zero");
  if (o.init == InitMethod::user) {
    PHM_CHECK(o.initial.has_value() && !o.initial->empty(), where, "init = user needs FitOptions::initial");
    const GaussianMixture& m = *o.initial;
    PHM_CHECK(m.n_components() == o.n_components && m.n_features() == X.cols() &&
                  m.covariance_type() == o.covariance_type,
              where, "the initial model (K = ", m.n_components(), ", d = ", m.n_features(), ", ",
              to_string(m.covariance_type()), ") does not match the fit (K = ", o.n_components, ", d = ", X.cols(),
              ", ", to_string(o.covariance_type), ")");
  }
}

/// Same model with means shifted by `shift` (a row vector), factors recomputed.
GaussianMixture shifted(const GaussianMixture& m, const Eigen::RowVectorXd& shift) {
  Matrix means = m.means().rowwise() + shift;
  return GaussianMixture(m.covariance_type(), m.weights(), std::move(means), m.covariances());
}

FitResult fit_impl(const ConstRef& X_in, const Vector& w, const FitOptions& o) {
  constexpr const char* where = "phm::gmm::fit";
  validate(X_in, w, o, where);
  // Work on data centred at their weighted mean: k-means distances, means and every
  // accumulation then see the spread, not the offset (values near 1e6 with spread 1e-3).
  const Eigen::RowVectorXd centre = (w.transpose() * X_in) / w.sum();
  const Eigen::RowVectorXd centre2 =
      centre + (w.transpose() * (X_in.rowwise() - centre)) / w.sum();  // second-pass refinement
  const Matrix X = X_in.rowwise() - centre2;
  const Vector data_var = column_variance(X, w);
  const unsigned threads = detail::resolve_threads(o.threads);

  FitResult result;
  const Index runs = o.init == InitMethod::user ? 1 : o.n_init;
  double best_bound = neg_inf;
  EmRun best;
  for (Index r = 0; r < runs; ++r) {
    Rng rng(derive_seed(o.seed, static_cast<std::uint64_t>(r)));
    GaussianMixture start = o.init == InitMethod::user ? shifted(*o.initial, -centre2) : initialise(X, w, o, rng, where);
    EmRun run = run_em(X, w, std::move(start), o, threads, data_var);
    result.runs.push_back(run.summary);
    if (r == 0 || run.summary.lower_bound > best_bound) {
      best_bound = run.summary.lower_bound;
      result.best_run = r;
      best = std::move(run);
    }
  }
  result.model = shifted(best.model, centre2);
  result.status = best.summary.status;
  result.n_iter = best.summary.n_iter;
  result.lower_bound = best.summary.lower_bound;
  result.history = std::move(best.history);
  result.collapsed_component = best.collapsed;
  result.reseeded_components = std::move(best.reseeded);
  return result;
}

}  // namespace

FitResult fit(const ConstRef& X, const FitOptions& options) {
  return fit_impl(X, Vector::Ones(X.rows()), options);
}

FitResult fit(const ConstRef& X, const Eigen::Ref<const Vector>& sample_weight, const FitOptions& options) {
  return fit_impl(X, sample_weight, options);
}

FitResult fit_warm(const ConstRef& X, const GaussianMixture& model, const FitOptions& options) {
  FitOptions o = options;
  o.init = InitMethod::user;
  o.initial = model;
  o.n_components = model.n_components();
  o.covariance_type = model.covariance_type();
  o.n_init = 1;
  return fit_impl(X, Vector::Ones(X.rows()), o);
}

GaussianMixture estimate_parameters(const ConstRef& X, const Eigen::Ref<const Vector>& sample_weight,
                                    const ConstRef& responsibilities, CovarianceType type, double reg_covar) {
  constexpr const char* where = "phm::gmm::estimate_parameters";
  PHM_CHECK(X.rows() > 0 && X.cols() > 0, where, "X must not be empty");
  check_all_finite(X.reshaped(), where, "X");
  PHM_CHECK(responsibilities.rows() == X.rows() && responsibilities.cols() >= 1, where, "responsibilities must be ",
            X.rows(), " x K, got ", responsibilities.rows(), " x ", responsibilities.cols());
  check_all_finite(responsibilities.reshaped(), where, "responsibilities");
  PHM_CHECK(sample_weight.size() == X.rows(), where, "sample_weight has ", sample_weight.size(), " entries, expected ",
            X.rows());
  PHM_CHECK(std::isfinite(reg_covar) && reg_covar >= 0, where, "reg_covar must be finite and >= 0");
  GaussianMixture m;
  Vector nk;
  const Index bad = estimate_into(X, sample_weight, responsibilities, type, reg_covar, m, &nk);
  if (bad >= 0) raise_singular(where, bad, nk[bad], type, reg_covar);
  return m;
}

SelectionResult select(const ConstRef& X, const SelectOptions& options) {
  constexpr const char* where = "phm::gmm::select";
  PHM_CHECK(options.k_min >= 1 && options.k_max >= options.k_min, where, "need 1 <= k_min <= k_max, got ",
            options.k_min, " and ", options.k_max);
  PHM_CHECK(!options.covariance_types.empty(), where, "covariance_types must not be empty");
  SelectionResult out;
  double best = std::numeric_limits<double>::infinity();
  bool any = false;
  for (CovarianceType type : options.covariance_types) {
    for (Index K = options.k_min; K <= options.k_max; ++K) {
      Candidate c;
      c.n_components = K;
      c.covariance_type = type;
      if (K > X.rows()) {
        c.error = "n_components exceeds the number of samples";
        out.candidates.push_back(std::move(c));
        continue;
      }
      FitOptions fo = options.fit;
      fo.n_components = K;
      fo.covariance_type = type;
      if (fo.init == InitMethod::user) fo.init = InitMethod::kmeans;
      try {
        FitResult r = fit(X, fo);
        c.ok = true;
        c.bic = r.model.bic(X);
        c.aic = r.model.aic(X);
        c.lower_bound = r.lower_bound;
        c.n_iter = r.n_iter;
        c.status = r.status;
        const double crit = options.criterion == Criterion::bic ? c.bic : c.aic;
        if (!any || crit < best) {
          best = crit;
          any = true;
          out.best = out.candidates.size();
          out.best_fit = std::move(r);
        }
      } catch (const invalid_argument& e) {
        if (X.rows() == 0 || X.cols() == 0) throw;
        c.error = e.what();
      }
      out.candidates.push_back(std::move(c));
    }
  }
  PHM_CHECK(any, where, "no candidate could be fitted (first error: ",
            out.candidates.empty() ? std::string() : out.candidates.front().error, ")");
  return out;
}

}  // namespace phm::gmm
