// phm::prognostics metrics.
#include <phm/prognostics.hpp>

#include <cmath>

namespace phm::prognostics {

namespace {

void check_pair(const Eigen::Ref<const Vector>& predicted, const Eigen::Ref<const Vector>& truth, const char* where) {
  PHM_CHECK(predicted.size() > 0, where, "predicted is empty");
  PHM_CHECK(predicted.size() == truth.size(), where, "predicted has ", predicted.size(), " entries but truth has ",
            truth.size());
  check_all_finite(predicted, where, "predicted");
  check_all_finite(truth, where, "truth");
}

void check_trajectory(const RulTrajectory& tr, const char* where) {
  const Index n = tr.time.size();
  PHM_CHECK(n > 0, where, "the trajectory is empty");
  PHM_CHECK(tr.true_rul.size() == n && tr.predicted_rul.size() == n, where, "time has ", n, " entries, true_rul ",
            tr.true_rul.size(), ", predicted_rul ", tr.predicted_rul.size());
  check_all_finite(tr.time, where, "time");
  check_all_finite(tr.true_rul, where, "true_rul");
  check_all_finite(tr.predicted_rul, where, "predicted_rul");
  check_finite(tr.end_of_life, where, "end_of_life");
  for (Index i = 1; i < n; ++i)
    PHM_CHECK(tr.time[i] > tr.time[i - 1], where, "time must be strictly increasing (time[", i, "] = ", tr.time[i],
              " <= time[", i - 1, "] = ", tr.time[i - 1], ")");
  PHM_CHECK(tr.end_of_life > tr.time[n - 1], where, "end_of_life ", tr.end_of_life, " must exceed the last time ",
            tr.time[n - 1]);
}

// First prediction at or after t_lambda = t_P + lambda (t_EoL - t_P).
Index lambda_index(const RulTrajectory& tr, double lambda, double& t_lambda, const char* where) {
  PHM_CHECK(lambda >= 0.0 && lambda < 1.0, where, "lambda must be in [0, 1), got ", lambda);
  t_lambda = tr.time[0] + lambda * (tr.end_of_life - tr.time[0]);
  for (Index i = 0; i < tr.time.size(); ++i)
    if (tr.time[i] >= t_lambda) return i;
  ::phm::detail::raise<invalid_argument>(where, ": no prediction at or after t_lambda = ", t_lambda,
                                         " (last prediction at ", tr.time[tr.time.size() - 1], ")");
}

double ra_at(const RulTrajectory& tr, Index i, const char* where) {
  PHM_CHECK(tr.true_rul[i] > 0.0, where, "true_rul[", i, "] must be > 0 for a relative accuracy, got ", tr.true_rul[i]);
  return 1.0 - std::abs(tr.true_rul[i] - tr.predicted_rul[i]) / tr.true_rul[i];
}

}  // namespace

double rmse(const Eigen::Ref<const Vector>& predicted, const Eigen::Ref<const Vector>& truth) {
  check_pair(predicted, truth, "phm::prognostics::rmse");
  return std::sqrt((predicted - truth).array().square().mean());
}

double mae(const Eigen::Ref<const Vector>& predicted, const Eigen::Ref<const Vector>& truth) {
  check_pair(predicted, truth, "phm::prognostics::mae");
  return (predicted - truth).array().abs().mean();
}

double bias(const Eigen::Ref<const Vector>& predicted, const Eigen::Ref<const Vector>& truth) {
  check_pair(predicted, truth, "phm::prognostics::bias");
  return (predicted - truth).mean();
}

double phm08_score(const Eigen::Ref<const Vector>& predicted, const Eigen::Ref<const Vector>& truth,
                   const Phm08Options& options) {
  constexpr const char* where = "phm::prognostics::phm08_score";
  check_pair(predicted, truth, where);
  PHM_CHECK(options.early_scale > 0 && options.late_scale > 0 && options.time_scale > 0, where,
            "early_scale, late_scale and time_scale must be > 0, got ", options.early_scale, ", ", options.late_scale,
            ", ", options.time_scale);
  double score = 0.0;
  for (Index j = 0; j < predicted.size(); ++j) {
    const double d = options.time_scale * (predicted[j] - truth[j]);
    score += d < 0 ? std::expm1(-d / options.early_scale) : std::expm1(d / options.late_scale);
  }
  return score;
}

AlphaLambdaResult alpha_lambda_accuracy(const RulTrajectory& trajectory, double alpha, double lambda) {
  constexpr const char* where = "phm::prognostics::alpha_lambda_accuracy";
  check_trajectory(trajectory, where);
  PHM_CHECK(alpha >= 0.0 && std::isfinite(alpha), where, "alpha must be finite and >= 0, got ", alpha);
  AlphaLambdaResult r;
  r.index = lambda_index(trajectory, lambda, r.time, where);
  const double truth = trajectory.true_rul[r.index], pred = trajectory.predicted_rul[r.index];
  r.lower = (1.0 - alpha) * truth;
  r.upper = (1.0 + alpha) * truth;
  r.accurate = pred >= r.lower && pred <= r.upper;
  return r;
}

PrognosticHorizonResult prognostic_horizon(const RulTrajectory& trajectory, double alpha, bool stay_inside) {
  constexpr const char* where = "phm::prognostics::prognostic_horizon";
  check_trajectory(trajectory, where);
  PHM_CHECK(alpha >= 0.0 && std::isfinite(alpha), where, "alpha must be finite and >= 0, got ", alpha);
  const Index n = trajectory.time.size();
  const double band = alpha * trajectory.end_of_life;
  auto inside = [&](Index i) { return std::abs(trajectory.predicted_rul[i] - trajectory.true_rul[i]) <= band; };
  PrognosticHorizonResult r;
  if (stay_inside) {
    Index first = n;
    for (Index i = n - 1; i >= 0 && inside(i); --i) first = i;
    if (first < n) {
      r.reached = true;
      r.index = first;
    }
  } else {
    for (Index i = 0; i < n; ++i) {
      if (inside(i)) {
        r.reached = true;
        r.index = i;
        break;
      }
    }
  }
  if (r.reached) {
    r.horizon = trajectory.end_of_life - trajectory.time[r.index];
    r.normalized = r.horizon / (trajectory.end_of_life - trajectory.time[0]);
  }
  return r;
}

double relative_accuracy(const RulTrajectory& trajectory, double lambda) {
  constexpr const char* where = "phm::prognostics::relative_accuracy";
  check_trajectory(trajectory, where);
  double t_lambda = 0.0;
  return ra_at(trajectory, lambda_index(trajectory, lambda, t_lambda, where), where);
}

double cumulative_relative_accuracy(const RulTrajectory& trajectory, double lambda) {
  constexpr const char* where = "phm::prognostics::cumulative_relative_accuracy";
  check_trajectory(trajectory, where);
  PHM_CHECK(lambda >= 0.0 && lambda <= 1.0, where, "lambda must be in [0, 1], got ", lambda);
  const double t_lambda = trajectory.time[0] + lambda * (trajectory.end_of_life - trajectory.time[0]);
  double sum = 0.0;
  Index count = 0;
  for (Index i = 0; i < trajectory.time.size() && trajectory.time[i] <= t_lambda; ++i) {
    sum += ra_at(trajectory, i, where);
    ++count;
  }
  return sum / static_cast<double>(count);  // count >= 1: time[0] <= t_lambda always
}

double monotonicity(const Eigen::Ref<const Vector>& values) {
  constexpr const char* where = "phm::prognostics::monotonicity";
  PHM_CHECK(values.size() >= 2, where, "need at least 2 values, got ", values.size());
  check_all_finite(values, where, "values");
  double s = 0.0;
  for (Index i = 1; i < values.size(); ++i) {
    const double d = values[i] - values[i - 1];
    s += d > 0 ? 1.0 : (d < 0 ? -1.0 : 0.0);
  }
  return std::abs(s) / static_cast<double>(values.size() - 1);
}

}  // namespace phm::prognostics

namespace phm::prognostics {

double phm2012_percent_error(double predicted_rul, double actual_rul) {
  constexpr const char* where = "phm::prognostics::phm2012_percent_error";
  check_finite(predicted_rul, where, "predicted_rul");
  check_finite(actual_rul, where, "actual_rul");
  PHM_CHECK(actual_rul > 0, where, "actual_rul must be positive, got ", actual_rul);
  return 100.0 * (actual_rul - predicted_rul) / actual_rul;
}

double phm2012_accuracy(double predicted_rul, double actual_rul) {
  const double er = phm2012_percent_error(predicted_rul, actual_rul);
  const double ln_half = std::log(0.5);
  return er <= 0 ? std::exp(-ln_half * er / 5.0) : std::exp(ln_half * er / 20.0);
}

double phm2012_score(const Eigen::Ref<const Vector>& predicted, const Eigen::Ref<const Vector>& truth) {
  check_pair(predicted, truth, "phm::prognostics::phm2012_score");
  double sum = 0;
  for (Index i = 0; i < predicted.size(); ++i) sum += phm2012_accuracy(predicted[i], truth[i]);
  return sum / static_cast<double>(predicted.size());
}

double interval_coverage(const Eigen::Ref<const Vector>& lower, const Eigen::Ref<const Vector>& upper,
                         const Eigen::Ref<const Vector>& truth) {
  constexpr const char* where = "phm::prognostics::interval_coverage";
  PHM_CHECK(truth.size() > 0 && lower.size() == truth.size() && upper.size() == truth.size(), where,
            "lower, upper and truth must have the same, non-zero size (", lower.size(), ", ", upper.size(), ", ",
            truth.size(), ")");
  Index inside = 0;
  for (Index i = 0; i < truth.size(); ++i) {
    PHM_CHECK(!std::isnan(lower[i]) && !std::isnan(upper[i]) && std::isfinite(truth[i]) && lower[i] <= upper[i], where,
              "entry ", i, ": need lower <= upper and finite truth (", lower[i], ", ", upper[i], ", ", truth[i], ")");
    if (truth[i] >= lower[i] && truth[i] <= upper[i]) ++inside;
  }
  return static_cast<double>(inside) / static_cast<double>(truth.size());
}

}  // namespace phm::prognostics
