// phm::prognostics::SimilarityModel — RUL from the training units whose indicator trajectory
// best matches the current one (pairwise trajectory similarity, as MATLAB's
// `pairwiseSimilarityModel`, with a time alignment).
#ifndef PHM_PROGNOSTICS_SIMILARITY_HPP
#define PHM_PROGNOSTICS_SIMILARITY_HPP

#include <phm/prognostics/degradation.hpp>

namespace phm::prognostics {

/// Options of SimilarityModel::fit().
struct SimilarityOptions {
  Index neighbours = 0;        ///< k; 0: ceil(units / 2)
  Index window_points = 64;    ///< observations compared (subsampled evenly from the history)
  Index grid_points = 400;     ///< alignment candidates per training unit
  double relative_spread = 0.1;
};

/**
 * @brief For every training unit j and candidate alignment τ (the unit's current age mapped to
 *        age τ of unit j, τ on a grid of j's ages), the distance
 *          d_j(τ) = mean_i (y_i − Y_j(τ − (t_n − t_i)))²
 *        over (at most `window_points` of) the current observations (t_i, y_i), i ≤ n, Y_j linearly
 *        interpolated; d_j = min_τ d_j(τ) and RUL_j = T_j − τ*, T_j unit j's failure age.
 *        The k nearest units give the RUL distribution: a Gaussian kernel mixture centred at their
 *        RUL_j, weights ∝ exp(−d_j / (2 d_min)), bandwidth 1.06·sd·k^{−1/5} (Silverman) plus
 *        `relative_spread`·RUL_j, sampled with the seed, truncated at 0.
 */
class SimilarityModel {
 public:
  using Options = SimilarityOptions;
  [[nodiscard]] static SimilarityModel fit(const std::vector<DegradationTrack>& tracks, const Options& options = {});
  void update(double t, double y);
  void reset();
  [[nodiscard]] double age() const noexcept { return time_.empty() ? 0.0 : time_.back(); }
  [[nodiscard]] RulDistribution predict(const PredictSettings& settings) const;
  [[nodiscard]] nlohmann::json to_json() const;
  [[nodiscard]] static SimilarityModel from_json(const nlohmann::json& j);
  [[nodiscard]] static constexpr std::string_view name() noexcept { return "similarity"; }

  /// Best alignment of the current history against training unit j: {distance, RUL_j}.
  [[nodiscard]] std::pair<double, double> match(std::size_t j) const;

 private:
  std::vector<DegradationTrack> training_;
  Options options_;
  std::vector<double> time_, value_;
};

}  // namespace phm::prognostics

#endif  // PHM_PROGNOSTICS_SIMILARITY_HPP
