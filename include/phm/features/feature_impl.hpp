// Definition of phm::features::extract_features (declared in feature.hpp, included from there).
#ifndef PHM_FEATURES_FEATURE_IMPL_HPP
#define PHM_FEATURES_FEATURE_IMPL_HPP

#include <phm/features/feature.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace phm::detail {

/// Append the values of one feature for window `k` at column `col`, checking size and finiteness.
template <class F>
void put_feature(const F& feature, const Eigen::Ref<const Vector>& window, Index k, Index width, Matrix& out,
                 Index& col) {
  const Vector v = feature.compute(window);
  PHM_CHECK(v.size() == width, "phm::features::extract_features", "a feature with ", width,
            " names returned ", v.size(), " values for window ", k);
  for (Index j = 0; j < width; ++j) {
    PHM_CHECK(std::isfinite(v[j]), "phm::features::extract_features", "feature column ", col + j,
              " is not finite (", v[j], ") for window ", k);
    out(k, col + j) = v[j];
  }
  col += width;
}

}  // namespace phm::detail

namespace phm::features {

template <WindowFeature... F>
FeatureMatrix extract_features(const Eigen::Ref<const Vector>& signal, const WindowOptions& options,
                               const F&... features) {
  constexpr const char* where = "phm::features::extract_features";
  static_assert(sizeof...(F) > 0, "extract_features needs at least one feature");
  options.validate(where);
  PHM_CHECK(signal.size() > 0, where, "the signal is empty");
  check_all_finite(signal, where, "signal");
  WindowLayout layout = window_layout(signal.size(), options);

  FeatureMatrix fm;
  std::vector<Index> widths;
  const auto add_names = [&](const auto& feature) {
    std::vector<std::string> names = feature.names();
    PHM_CHECK(!names.empty(), where, "a feature has no names");
    widths.push_back(static_cast<Index>(names.size()));
    for (auto& name : names) {
      PHM_CHECK(std::find(fm.names.begin(), fm.names.end(), name) == fm.names.end(), where,
                "duplicate feature name '", name, "'");
      fm.names.push_back(std::move(name));
    }
  };
  (add_names(features), ...);

  fm.values.resize(layout.count(), static_cast<Index>(fm.names.size()));
  for (Index k = 0; k < layout.count(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const auto window = signal.segment(layout.starts[ku], layout.lengths[ku]);
    Index col = 0;
    std::size_t which = 0;
    (::phm::detail::put_feature(features, window, k, widths[which++], fm.values, col), ...);
  }
  fm.starts = std::move(layout.starts);
  fm.lengths = std::move(layout.lengths);
  return fm;
}

}  // namespace phm::features

#endif  // PHM_FEATURES_FEATURE_IMPL_HPP
