// The README's usage example: simulate the paper's modes, build the GMM-NLL health
// indicator on the healthy ones and print each mode's Normalized-RUL (paper §3-§5).
#include <phm/phm.hpp>

#include <iostream>

int main() {
  using namespace phm;
  const auto modes = dynamics::run_scenario(dynamics::Drivetrain{}, dynamics::paper_modes(), {});  // M0–M9, 20 s each

  std::vector<features::FeatureMatrix> windows;  // the paper's 8 features per 0.1 s window of α
  Matrix healthy(0, 8);
  for (const auto& m : modes) {
    windows.push_back(features::extract(m.alpha, {.length = 100, .hop = 100}));
    if (!m.healthy) continue;
    const Matrix& w = windows.back().values;  // stack the healthy modes' windows (M0–M2)
    healthy.conservativeResize(healthy.rows() + w.rows(), Eigen::NoChange);
    healthy.bottomRows(w.rows()) = w;
  }
  const auto hi = health::GmmNllIndicator::fit(healthy);  // standardise, K by BIC over 1..8 (Eq. 2-3)
  const auto reference = health::HealthReference::from_healthy(hi.evaluate(healthy), 7.0);  // Eq. 6

  for (std::size_t k = 0; k < modes.size(); ++k) {
    const double median_hi = health::median(hi.evaluate(windows[k].values));  // Eq. 4
    std::cout << modes[k].name << "  HI " << median_hi << "  Normalized-RUL " << reference.normalized_rul(median_hi)
              << '\n';  // Eq. 5
  }
}
