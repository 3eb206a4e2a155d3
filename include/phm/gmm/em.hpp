// phm::gmm::fit — maximum-likelihood fit of a Gaussian mixture by expectation–maximisation.
#ifndef PHM_GMM_EM_HPP
#define PHM_GMM_EM_HPP

#include <phm/gmm/gaussian_mixture.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace phm::gmm {

/// How the first parameters of every restart are chosen.
enum class InitMethod {
  kmeans,            ///< Lloyd's k-means (seeded by greedy k-means++), hard responsibilities (scikit-learn default)
  kmeans_plus_plus,  ///< greedy k-means++ centres only, points assigned to the nearest centre
  random,            ///< uniform random responsibilities, normalised per row (scikit-learn "random")
  random_from_data,  ///< K distinct random rows as centres, points assigned to the nearest centre
  user,              ///< FitOptions::initial as the start of every restart (or a warm start)
};

/// "kmeans", "k-means++", "random", "random_from_data", "user".
[[nodiscard]] std::string_view to_string(InitMethod method) noexcept;
/// Inverse of to_string() (also accepts "kmeans++"). @throws phm::invalid_argument.
[[nodiscard]] InitMethod parse_init_method(std::string_view name);

/// What EM does when a component collapses (its regularised covariance is not positive
/// definite, e.g. all its weight on one point with reg_covar = 0).
enum class CollapsePolicy {
  stop,    ///< stop the run, report the component; the model keeps the last valid parameters
  reseed,  ///< move the component to the worst-explained sample with the data's diagonal
           ///< covariance and weight 1/N, then continue (at most 10 times per run; each reported)
};

/// How an EM run ended. Not converging is an outcome, not an error.
enum class FitStatus {
  converged,         ///< |Δ mean log-likelihood| < tol
  max_iter_reached,  ///< the iteration limit came first (also max_iter = 0)
  collapsed,         ///< a component collapsed under CollapsePolicy::stop (see FitResult)
};
[[nodiscard]] std::string_view to_string(FitStatus status) noexcept;

/// Settings of fit(). Defaults: the reference scenario, docs/reference_scenario.md (K chosen by the caller, 5 restarts, reg 1e-6, seed 42)
/// and scikit-learn 1.2 for the rest (tol 1e-3 on the mean log-likelihood, max_iter 100, kmeans).
struct FitOptions {
  Index n_components = 1;                                ///< K >= 1, at most the number of rows
  CovarianceType covariance_type = CovarianceType::full;  ///< reference scenario: full
  double tol = 1e-3;        ///< convergence when |Δ per-sample mean log-likelihood| < tol (scikit-learn)
  double reg_covar = 1e-6;  ///< absolute value added to every covariance diagonal (scikit-learn)
  Index max_iter = 100;     ///< EM iterations per restart (0 returns the initialisation)
  Index n_init = 5;         ///< restarts (reference scenario: 5); the run with the largest final lower bound wins
  InitMethod init = InitMethod::kmeans;
  std::uint64_t seed = default_seed;  ///< restart r uses derive_seed(seed, r)
  unsigned threads = 0;               ///< E-step threads (0: hardware); results do not depend on it
  CollapsePolicy on_collapse = CollapsePolicy::stop;
  Index kmeans_max_iter = 300;  ///< Lloyd iterations of the kmeans initialisation
  /// Start parameters for InitMethod::user (same K, d and covariance type as requested).
  std::optional<GaussianMixture> initial;
  /// Called once per EM iteration ("gmm.em", iteration, max_iter) of each restart.
  ProgressCallback progress;
};

/// One restart of fit().
struct RunSummary {
  double lower_bound = 0;  ///< final mean log-likelihood of the run
  Index n_iter = 0;
  FitStatus status = FitStatus::max_iter_reached;
};

/// Outcome of fit(): the best restart's model and how every restart went.
struct FitResult {
  GaussianMixture model;  ///< parameters after the last M-step of the best restart
  FitStatus status = FitStatus::max_iter_reached;
  Index n_iter = 0;  ///< EM iterations of the best restart (scikit-learn `n_iter_`)
  /// Mean log-likelihood of the parameters *before* the last M-step (scikit-learn
  /// `lower_bound_`); weighted mean with sample weights.
  double lower_bound = 0;
  std::vector<double> history;  ///< lower bound after every iteration of the best restart
  std::vector<RunSummary> runs;  ///< every restart, in order
  Index best_run = 0;
  Index collapsed_component = -1;             ///< component that collapsed (status collapsed), else −1
  std::vector<Index> reseeded_components;     ///< components re-seeded under CollapsePolicy::reseed
  [[nodiscard]] bool converged() const noexcept { return status == FitStatus::converged; }
};

/**
 * @brief Fit a Gaussian mixture to the rows of X by EM (Dempster, Laird & Rubin 1977), with
 *        scikit-learn 1.2's iteration and convergence semantics.
 *
 * Each iteration runs the E-step with the current parameters (log-sum-exp responsibilities) and
 * the M-step on them; the iteration's lower bound is the E-step's mean log-likelihood. Covariances
 * are accumulated *centred* (shifted by the current means, then corrected exactly), in double, and
 * regularised by reg_covar on the diagonal. The E-step runs over fixed blocks of rows whose partial
 * sums are reduced in block order, so the result is the same for any `threads`.
 *
 * @param sample_weight optional non-negative weight per row (empty: all 1); an integer weight is
 *        equivalent to repeating the row.
 * @throws phm::invalid_argument on empty or non-finite X, K outside [1, N], bad options, an
 *         `initial` model of the wrong shape, or data so degenerate that the initial covariance
 *         of some component is singular (the message names it and suggests reg_covar).
 */
[[nodiscard]] FitResult fit(const Eigen::Ref<const Matrix>& X, const FitOptions& options = {});
[[nodiscard]] FitResult fit(const Eigen::Ref<const Matrix>& X, const Eigen::Ref<const Vector>& sample_weight,
                            const FitOptions& options = {});

/// Continue EM from `model` (scikit-learn `warm_start=True`): one run, no initialisation.
[[nodiscard]] FitResult fit_warm(const Eigen::Ref<const Matrix>& X, const GaussianMixture& model,
                                 const FitOptions& options = {});

/**
 * @brief Parameters of a mixture from given responsibilities (an exact, two-pass centred M-step):
 *        n_k = Σ w r_nk + 10ε, μ_k = Σ w r x / n_k, Σ_k = Σ w r (x−μ_k)(x−μ_k)ᵀ / n_k + reg·I.
 * @throws phm::invalid_argument on shape mismatch or a singular covariance (naming the component).
 */
[[nodiscard]] GaussianMixture estimate_parameters(const Eigen::Ref<const Matrix>& X,
                                                  const Eigen::Ref<const Vector>& sample_weight,
                                                  const Eigen::Ref<const Matrix>& responsibilities,
                                                  CovarianceType type, double reg_covar);

/// Criterion minimised by select().
enum class Criterion { bic, aic };

/// Settings of select(): a grid over K and covariance types (reference scenario: K = 1..8, full).
struct SelectOptions {
  Index k_min = 1;
  Index k_max = 8;
  std::vector<CovarianceType> covariance_types{CovarianceType::full};
  Criterion criterion = Criterion::bic;
  FitOptions fit;  ///< everything but n_components / covariance_type
};

/// One point of the selection grid.
struct Candidate {
  Index n_components = 0;
  CovarianceType covariance_type = CovarianceType::full;
  bool ok = false;  ///< false: the fit was impossible (K > N or degenerate data; see `error`)
  double bic = 0, aic = 0;
  double lower_bound = 0;
  Index n_iter = 0;
  FitStatus status = FitStatus::max_iter_reached;
  std::string error;
};

/// Outcome of select(): the whole criterion curve and the chosen fit.
struct SelectionResult {
  std::vector<Candidate> candidates;  ///< in grid order (type-major, then K ascending)
  std::size_t best = 0;               ///< index into candidates
  FitResult best_fit;
};

/**
 * @brief Fit every (K, covariance type) of the grid and keep the one with the smallest criterion
 *        (ties: fewer parameters first, i.e. grid order). BIC/AIC use the final parameters.
 * @throws phm::invalid_argument on bad options or when no candidate could be fitted.
 */
[[nodiscard]] SelectionResult select(const Eigen::Ref<const Matrix>& X, const SelectOptions& options = {});

}  // namespace phm::gmm

#endif  // PHM_GMM_EM_HPP
