// The built-in features of phm::features as WindowFeature types (paper §4; definitions in
// time_domain.hpp): each delegates to window_features() and keeps its own columns.
#include <phm/features/feature.hpp>

namespace phm::features {
namespace {

constexpr Index paper_count = 8;
constexpr Index shape_count = 5;

FeatureSet spectral_set(const SpectralFeatures& f) {
  FeatureSet set;
  set.spectral = true;
  set.sampling_rate = f.sampling_rate;
  set.band_edges = f.band_edges;
  return set;
}

}  // namespace

std::vector<std::string> TimeDomainFeatures::names() const { return paper_feature_names(); }

Vector TimeDomainFeatures::compute(const Eigen::Ref<const Vector>& window) const {
  return window_features(window, FeatureSet::paper());
}

std::vector<std::string> ShapeStatistics::names() const {
  FeatureSet set;
  set.shape_statistics = true;
  std::vector<std::string> all = set.names();
  return {all.begin() + paper_count, all.end()};
}

Vector ShapeStatistics::compute(const Eigen::Ref<const Vector>& window) const {
  FeatureSet set;
  set.shape_statistics = true;
  return window_features(window, set).tail(shape_count);
}

std::vector<std::string> SpectralFeatures::names() const {
  std::vector<std::string> all = spectral_set(*this).names();
  return {all.begin() + paper_count, all.end()};
}

Vector SpectralFeatures::compute(const Eigen::Ref<const Vector>& window) const {
  const FeatureSet set = spectral_set(*this);
  return window_features(window, set).tail(set.size() - paper_count);
}

}  // namespace phm::features
