// phm — umbrella header: every module of the library.
//   phm/core.hpp      version, errors, random streams, shared types
//   phm/io.hpp        CSV tables, JSON files, atomic writes
//   phm/dynamics.hpp  §2–3 drivetrain simulator and degradation scenarios
//   phm/features.hpp  §4   windows, time-domain features, PCA, Mahalanobis
//   phm/gmm.hpp       §5   Gaussian mixture fitted by EM
//   phm/health.hpp    §5   health indicators, Normalized-RUL, quality metrics
//   phm/cwt.hpp       §6   continuous wavelet transform
//   phm/lstm.hpp      §6   LSTM regressor and RUL metrics
#ifndef PHM_PHM_HPP
#define PHM_PHM_HPP

#include <phm/core.hpp>
#include <phm/io.hpp>
#if __has_include(<phm/dynamics.hpp>)
#include <phm/dynamics.hpp>
#endif
#if __has_include(<phm/features.hpp>)
#include <phm/features.hpp>
#endif
#if __has_include(<phm/gmm.hpp>)
#include <phm/gmm.hpp>
#endif
#if __has_include(<phm/health.hpp>)
#include <phm/health.hpp>
#endif
#if __has_include(<phm/cwt.hpp>)
#include <phm/cwt.hpp>
#endif
#if __has_include(<phm/lstm.hpp>)
#include <phm/lstm.hpp>
#endif

#endif  // PHM_PHM_HPP
