// Shared types and the one data-layout convention of phm (docs/conventions.md):
// a data set is an N x D matrix, one observation per ROW, one feature per column,
// as in scikit-learn, PyTorch and the CSV files phm reads and writes.
// Signals are column vectors. Units are SI everywhere. The default scalar is double.
#ifndef PHM_CORE_TYPES_HPP
#define PHM_CORE_TYPES_HPP

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <string_view>

namespace phm {

using Index = Eigen::Index;

template <class Scalar = double>
using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <class Scalar = double>
using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
template <class Scalar = double>
using RowVectorX = Eigen::Matrix<Scalar, 1, Eigen::Dynamic>;

using Matrix = MatrixX<double>;
using Vector = VectorX<double>;
using RowVector = RowVectorX<double>;

/// Progress of a long operation: `stage` names what is running, `done` of `total` units finished.
/// Return value is ignored; the library calls it from the calling thread only.
using ProgressCallback = std::function<void(std::string_view stage, std::size_t done, std::size_t total)>;

}  // namespace phm

#endif  // PHM_CORE_TYPES_HPP
