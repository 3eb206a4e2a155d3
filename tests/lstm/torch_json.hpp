// Shared by the LSTM tests that read PyTorch fixtures (tests/data/lstm/*.json).
#ifndef PHM_TESTS_LSTM_TORCH_JSON_HPP
#define PHM_TESTS_LSTM_TORCH_JSON_HPP

#include <phm/core.hpp>

#include <nlohmann/json.hpp>

namespace phm_test {

/// A torch tensor dumped by tolist(): a list of rows, or a flat list (a column vector).
inline phm::Matrix json_matrix(const nlohmann::json& j) {
  using phm::Index;
  if (!j.front().is_array()) {
    phm::Matrix m(static_cast<Index>(j.size()), 1);
    for (std::size_t r = 0; r < j.size(); ++r) m(static_cast<Index>(r), 0) = j[r].get<double>();
    return m;
  }
  phm::Matrix m(static_cast<Index>(j.size()), static_cast<Index>(j.front().size()));
  for (std::size_t r = 0; r < j.size(); ++r)
    for (std::size_t c = 0; c < j[r].size(); ++c) m(static_cast<Index>(r), static_cast<Index>(c)) = j[r][c].get<double>();
  return m;
}

}  // namespace phm_test

#endif  // PHM_TESTS_LSTM_TORCH_JSON_HPP
