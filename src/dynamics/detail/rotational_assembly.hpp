// The assembled form of a rotational::Model: nodes, free coordinates, force elements with their
// node indices, permanent kinematic rows, friction elements, and the Lagrange-multiplier solve
// cached per configuration (internal to src/dynamics).
#ifndef PHM_SRC_DYNAMICS_ROTATIONAL_ASSEMBLY_HPP
#define PHM_SRC_DYNAMICS_ROTATIONAL_ASSEMBLY_HPP

#include <phm/dynamics/rotational.hpp>

#include <Eigen/Dense>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <memory>
#include <string>
#include <vector>

namespace phm::dynamics::rotational::detail {

/// A linear kinematic row Σ coef·ω̇[node] = r(t) over free node indices.
struct Row {
  std::vector<std::pair<int, double>> coef;
};

struct ForceRef {
  const ForceBase* element = nullptr;
  std::size_t component = 0;
  std::array<int, 3> free{-1, -1, -1};     ///< free index per port slot (−1: grounded)
  std::array<double, 3> ground{0, 0, 0};   ///< angle of a grounded port
  std::size_t ports = 0, z_offset = 0, z_count = 0;
};

struct KinematicRef {
  std::size_t component = 0;
  Row row;
  const Motion* motion = nullptr;  ///< prescribed motion (rhs a(t)), else rhs 0
  int lossy = -1;                  ///< index into Assembly::lossy when the row is a LossyGear's
};

/// A LossyGear: its permanent kinematic row and the nodes of its three flanges.
struct LossyRef {
  std::size_t component = 0;
  const LossyGear* gear = nullptr;
  std::size_t row = 0;       ///< index into Assembly::kinematic
  int a = -1, b = -1, s = -1;  ///< free indices of flange_a, flange_b, support (−1 = grounded)
};

/// Configuration code of one LossyGear: stuck, or rolling forward/backward with flange_a or
/// flange_b driving (which fixes the linear torque law of rotational_components.hpp).
enum class LossyCode : std::uint8_t { stuck = 0, forward_a = 1, forward_b = 2, backward_a = 3, backward_b = 4 };

struct FrictionRef {
  std::size_t component = 0;
  const Friction* friction = nullptr;
  int p = -1, q = -1;  ///< ω_rel = ω_p − ω_q (free indices, −1 = grounded)
};

struct Assembly {
  std::vector<std::string> names;       ///< per component
  std::vector<int> output_node;         ///< per component: free index of its first flange (−1: none)
  std::vector<bool> has_motion_output;  ///< inertias and frictions get phi/w/a columns
  std::size_t n = 0;                    ///< free nodes
  Eigen::VectorXd J, phi0, w0;
  std::size_t z_count = 0;
  std::vector<double> z0;
  std::vector<ForceRef> forces;
  std::vector<KinematicRef> kinematic;
  std::vector<FrictionRef> frictions;
  std::vector<std::shared_ptr<const ForceBase>> keep_alive;
  std::vector<Friction> friction_store;
  std::vector<Motion> motion_store;
  std::vector<LossyRef> lossy;
  std::vector<LossyGear> lossy_store;

  /// Inverse of the KKT matrix for the configuration `locked` (bit i: friction i locked) and
  /// `lossy` (3 bits per LossyGear j at bit 3j, a LossyCode). Rows: permanent rows,
  /// the locked frictions in index order, then one lock row (w_a = 0) per stuck LossyGear.
  /// A rolling LossyGear's column is (1, −ratio·k, ratio·k − 1) instead of its row's
  /// (1, −ratio, ratio − 1): its flange_b torque is k times the ideal one. nullopt when singular.
  [[nodiscard]] std::optional<Eigen::MatrixXd> kkt_inverse(std::uint64_t locked, std::uint64_t lossy) const;
};

}  // namespace phm::dynamics::rotational::detail

#endif
