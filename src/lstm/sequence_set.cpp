// phm::lstm::SequenceSet, make_sequences, chronological_split.
#include <phm/lstm/sequence_set.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace phm::lstm {

SequenceSet::SequenceSet(Index feature_count) : features_(feature_count) {
  PHM_CHECK(feature_count >= 1, "phm::lstm::SequenceSet", "feature_count must be >= 1, got ", feature_count);
}

std::size_t SequenceSet::at(Index n) const {
  PHM_CHECK(n >= 0 && n < size(), "phm::lstm::SequenceSet", "sequence index ", n, " out of range [0, ", size(), ")");
  return static_cast<std::size_t>(n);
}

Index SequenceSet::max_length() const noexcept {
  Index longest = 0;
  for (std::size_t n = 0; n + 1 < offsets_.size(); ++n) longest = std::max(longest, offsets_[n + 1] - offsets_[n]);
  return longest;
}

FramesView SequenceSet::frames(Index n) const {
  const auto k = at(n);
  return FramesView(data_.data() + offsets_[k] * features_, offsets_[k + 1] - offsets_[k], features_);
}

Vector SequenceSet::targets() const {
  return Eigen::Map<const Vector>(targets_.data(), static_cast<Index>(targets_.size()));
}

void SequenceSet::add(const Eigen::Ref<const Matrix>& frames, double target, int group) {
  constexpr const char* where = "phm::lstm::SequenceSet::add";
  if (features_ == 0 && empty()) {
    PHM_CHECK(frames.cols() >= 1, where, "frames must have at least one feature column");
    features_ = frames.cols();
  }
  PHM_CHECK(frames.cols() == features_, where, "frames has ", frames.cols(), " features but the set has ", features_);
  PHM_CHECK(frames.rows() >= 1, where, "a sequence needs at least one frame");
  check_all_finite(frames.reshaped(), where, "frames");
  check_finite(target, where, "target");
  for (Index t = 0; t < frames.rows(); ++t)
    for (Index j = 0; j < frames.cols(); ++j) data_.push_back(frames(t, j));
  offsets_.push_back(offsets_.back() + frames.rows());
  targets_.push_back(target);
  groups_.push_back(group);
}

void SequenceSet::append(const SequenceSet& other) {
  if (other.empty()) return;
  if (empty() && features_ == 0) features_ = other.features_;
  PHM_CHECK(other.features_ == features_, "phm::lstm::SequenceSet::append", "other has ", other.features_,
            " features but this set has ", features_);
  const Index base = offsets_.back();
  data_.insert(data_.end(), other.data_.begin(), other.data_.end());
  for (std::size_t n = 1; n < other.offsets_.size(); ++n) offsets_.push_back(base + other.offsets_[n]);
  targets_.insert(targets_.end(), other.targets_.begin(), other.targets_.end());
  groups_.insert(groups_.end(), other.groups_.begin(), other.groups_.end());
}

SequenceSet SequenceSet::subset(const std::vector<Index>& indices) const {
  SequenceSet out;
  out.features_ = features_;
  for (const Index n : indices) {
    const auto k = at(n);
    const auto first = data_.begin() + offsets_[k] * features_;
    const auto last = data_.begin() + offsets_[k + 1] * features_;
    out.data_.insert(out.data_.end(), first, last);
    out.offsets_.push_back(out.offsets_.back() + offsets_[k + 1] - offsets_[k]);
    out.targets_.push_back(targets_[k]);
    out.groups_.push_back(groups_[k]);
  }
  return out;
}

namespace {

double median_of(std::vector<double> v) {
  const auto n = v.size();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (n % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(v.begin(), mid);
  return 0.5 * (lower + upper);
}

}  // namespace

SequenceSet make_sequences(const Eigen::Ref<const Matrix>& frames, const Eigen::Ref<const Vector>& window_targets,
                           const SequenceOptions& options, int group) {
  constexpr const char* where = "phm::lstm::make_sequences";
  PHM_CHECK(options.length >= 1, where, "options.length must be >= 1, got ", options.length);
  PHM_CHECK(options.stride >= 1, where, "options.stride must be >= 1, got ", options.stride);
  PHM_CHECK(frames.cols() >= 1, where, "frames must have at least one feature column");
  PHM_CHECK(frames.rows() == window_targets.size(), where, "frames has ", frames.rows(),
            " rows but window_targets has ", window_targets.size(), " entries");
  PHM_CHECK(frames.rows() >= options.length, where, "need at least options.length = ", options.length,
            " windows, got ", frames.rows());
  check_all_finite(frames.reshaped(), where, "frames");
  check_all_finite(window_targets, where, "window_targets");
  SequenceSet out(frames.cols());
  for (Index start = 0; start + options.length <= frames.rows(); start += options.stride) {
    const auto rows = window_targets.segment(start, options.length);
    const double target = options.target == SequenceTarget::last
                              ? rows[options.length - 1]
                              : median_of(std::vector<double>(rows.begin(), rows.end()));
    out.add(frames.middleRows(start, options.length), target, group);
  }
  return out;
}

Split chronological_split(const SequenceSet& sequences, const SplitOptions& options) {
  constexpr const char* where = "phm::lstm::chronological_split";
  PHM_CHECK(options.train_fraction >= 0.0 && options.train_fraction <= 1.0, where,
            "options.train_fraction must be in [0, 1], got ", options.train_fraction);
  PHM_CHECK(options.validation_fraction >= 0.0 && options.validation_fraction <= 1.0, where,
            "options.validation_fraction must be in [0, 1], got ", options.validation_fraction);
  std::map<int, std::vector<Index>> by_group;
  for (Index n = 0; n < sequences.size(); ++n) by_group[sequences.group(n)].push_back(n);
  Split split;
  for (const auto& [group, members] : by_group) {
    const auto n = members.size();
    const auto n_fit = static_cast<std::size_t>(std::floor(options.train_fraction * static_cast<double>(n)));
    const auto n_val = static_cast<std::size_t>(std::floor(options.validation_fraction * static_cast<double>(n_fit)));
    for (std::size_t k = 0; k < n; ++k) {
      auto& part = k < n_fit - n_val ? split.train : (k < n_fit ? split.validation : split.test);
      part.push_back(members[k]);
    }
  }
  std::sort(split.train.begin(), split.train.end());
  std::sort(split.validation.begin(), split.validation.end());
  std::sort(split.test.begin(), split.test.end());
  return split;
}

}  // namespace phm::lstm
