// phm::features — paper §4: windows of the load angular acceleration α(t), time-domain (and
// opt-in shape/spectral) features, standardization, PCA, the Mahalanobis-distance baseline with
// χ² thresholds, and the Gaussian-fit diagnostics (the BIC count of healthy clusters, which
// needs a mixture, is phm::health::healthy_clusters).
//
//   auto fm = phm::features::extract(alpha, {.length = 100, .hop = 100});     // N × 8, named
//   auto scaler = phm::features::Standardizer::fit(healthy);                    // z-scores
//   auto pca = phm::features::Pca::fit(scaler.transform(healthy));              // Fig. 4
//   auto md = phm::features::MahalanobisModel::fit(scaler.transform(healthy));  // Fig. 5
//   double far = phm::features::false_alarm_rate(md, scaler.transform(held_out), 0.95);
#ifndef PHM_FEATURES_HPP
#define PHM_FEATURES_HPP

#include <phm/core.hpp>
#include <phm/features/chi_square.hpp>
#include <phm/features/diagnostics.hpp>
#include <phm/features/feature.hpp>
#include <phm/features/mahalanobis.hpp>
#include <phm/features/pca.hpp>
#include <phm/features/spectral.hpp>
#include <phm/features/standardizer.hpp>
#include <phm/features/time_domain.hpp>
#include <phm/features/windowing.hpp>

#endif  // PHM_FEATURES_HPP
