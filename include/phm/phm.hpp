// phm — umbrella header: every module of the library.
//   phm/core.hpp         version, errors, random streams, shared types
//   phm/io.hpp           CSV tables, JSON files and readers, atomic writes
//   phm/dynamics.hpp     §2–3 drivetrain simulator, degradation modes, FMEA
//   phm/features.hpp     §4   windows, time-domain features, PCA, Mahalanobis
//   phm/gmm.hpp          §5   Gaussian mixture fitted by EM
//   phm/health.hpp       §5   health indicators, Normalized-RUL, quality metrics
//   phm/cwt.hpp          §6   continuous wavelet transform
//   phm/lstm.hpp         §6   LSTM regressor
//   phm/prognostics.hpp  §6   RUL metrics
//   phm/pipeline.hpp     all  the paper end to end
#ifndef PHM_PHM_HPP
#define PHM_PHM_HPP

#include <phm/core.hpp>
#include <phm/cwt.hpp>
#include <phm/dynamics.hpp>
#include <phm/features.hpp>
#include <phm/fleet.hpp>
#include <phm/gmm.hpp>
#include <phm/health.hpp>
#include <phm/io.hpp>
#include <phm/lstm.hpp>
#include <phm/pipeline.hpp>
#include <phm/prognostics.hpp>
#include <phm/sweep.hpp>

#endif  // PHM_PHM_HPP
