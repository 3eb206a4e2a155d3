// phm::lstm::SequenceSet — N sequences of T_n frames of F features, one target each;
// make_sequences() (sliding windows over a frame matrix) and chronological_split().
#ifndef PHM_LSTM_SEQUENCE_SET_HPP
#define PHM_LSTM_SEQUENCE_SET_HPP

#include <phm/core.hpp>

#include <cstdint>
#include <vector>

namespace phm::lstm {

/// Row-major T x F view of one sequence's frames (row t = frame t).
using FramesView = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

/**
 * @brief A set of N sequences for many-to-one regression.
 *
 * Sequence n has `length(n)` >= 1 frames of `feature_count()` features (lengths may differ),
 * a scalar target and an integer group label (reference scenario: the degradation mode; used by
 * chronological_split()). Frames are stored contiguously, one frame per row, in the order
 * the sequences were added, so a set built mode by mode keeps each mode's time order.
 * Values are double; a Model<float> converts when it assembles a batch.
 */
class SequenceSet {
 public:
  SequenceSet() = default;
  /// An empty set whose sequences will have `feature_count` features. @throws if < 1.
  explicit SequenceSet(Index feature_count);

  [[nodiscard]] Index size() const noexcept { return static_cast<Index>(targets_.size()); }
  [[nodiscard]] bool empty() const noexcept { return targets_.empty(); }
  [[nodiscard]] Index feature_count() const noexcept { return features_; }
  [[nodiscard]] Index length(Index n) const { return offsets_[at(n) + 1] - offsets_[at(n)]; }
  /// Longest sequence (0 for an empty set).
  [[nodiscard]] Index max_length() const noexcept;
  /// Frames of sequence n, T_n x F.
  [[nodiscard]] FramesView frames(Index n) const;
  [[nodiscard]] double target(Index n) const { return targets_[at(n)]; }
  [[nodiscard]] int group(Index n) const { return groups_[at(n)]; }
  /// All targets, in order (N).
  [[nodiscard]] Vector targets() const;
  [[nodiscard]] const std::vector<int>& groups() const noexcept { return groups_; }

  /// Append one sequence (T x F, T >= 1). @throws on a feature-count mismatch, an empty
  /// sequence, or a non-finite frame value or target.
  void add(const Eigen::Ref<const Matrix>& frames, double target, int group = 0);
  /// Append every sequence of `other` (same feature count; an empty set adopts it).
  void append(const SequenceSet& other);
  /// The sequences at `indices`, in that order. @throws on an index out of range.
  [[nodiscard]] SequenceSet subset(const std::vector<Index>& indices) const;

 private:
  [[nodiscard]] std::size_t at(Index n) const;

  Index features_ = 0;
  std::vector<double> data_;          // frames, row-major, sequence after sequence
  std::vector<Index> offsets_{0};     // frame offsets: sequence n is rows [offsets_[n], offsets_[n+1])
  std::vector<double> targets_;
  std::vector<int> groups_;
};

/// How a sequence's target is derived from its windows' targets.
enum class SequenceTarget {
  median,  ///< median over the sequence's windows (reference scenario default: Eq. 4 applied to the sequence)
  last,    ///< the target of the sequence's last window
};

/// Options of make_sequences() (defaults: reference scenario "CWT–LSTM").
struct SequenceOptions {
  Index length = 10;                          ///< frames per sequence (10 windows of 0.1 s = 1 s)
  Index stride = 1;                           ///< windows between the starts of consecutive sequences
  SequenceTarget target = SequenceTarget::median;
};

/**
 * @brief Sliding sequences over consecutive frames: sequence k holds rows
 *        [k·stride, k·stride + length) of `frames` (n_windows x F), k = 0 … ⌊(n − length)/stride⌋.
 *
 * Its target is the median (numpy convention: mean of the two middle values for an even
 * count) or the last of the per-window targets over the same rows. Every sequence gets `group`.
 * @throws phm::invalid_argument if sizes disagree, n_windows < length, length or stride < 1,
 *         or a value is not finite.
 */
[[nodiscard]] SequenceSet make_sequences(const Eigen::Ref<const Matrix>& frames,
                                         const Eigen::Ref<const Vector>& window_targets,
                                         const SequenceOptions& options = {}, int group = 0);

/// Fractions of chronological_split() (reference scenario defaults).
struct SplitOptions {
  double train_fraction = 0.7;       ///< first part of every group used for fitting (train + validation)
  double validation_fraction = 0.15; ///< last part of that first part held out for early stopping
};

/// Indices into a SequenceSet, each list in increasing (time) order.
struct Split {
  std::vector<Index> train;
  std::vector<Index> validation;
  std::vector<Index> test;
};

/**
 * @brief Chronological split within every group (docs/reference_scenario.md): of a group's n sequences, in the order
 *        they appear in the set, the first n_fit = ⌊train_fraction·n⌋ are for fitting, of which the
 *        last n_val = ⌊validation_fraction·n_fit⌋ are validation, and the remaining n − n_fit are test.
 *
 * Floors are our choice (the reference scenario gives only the fractions); with the reference scenario's
 * 181 sequences per mode this gives 108 train, 18 validation and 55 test sequences per mode.
 * Sequences overlapping the boundary share windows (stride 1): the split is in time, not a
 * leakage-free partition of windows.
 * @throws phm::invalid_argument if a fraction is outside [0, 1].
 */
[[nodiscard]] Split chronological_split(const SequenceSet& sequences, const SplitOptions& options = {});

}  // namespace phm::lstm

#endif  // PHM_LSTM_SEQUENCE_SET_HPP
