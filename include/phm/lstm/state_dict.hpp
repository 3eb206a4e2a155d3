// JSON (de)serialization of phm::lstm::Model with PyTorch state_dict names and shapes.
#ifndef PHM_LSTM_STATE_DICT_HPP
#define PHM_LSTM_STATE_DICT_HPP

#include <phm/core.hpp>
#include <phm/lstm/model.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>

namespace phm::lstm {

/**
 * @brief The model as a "phm.lstm" document, version 1:
 * @code{.json}
 * { "format": "phm.lstm", "version": 1,
 *   "config": { "input_size": F, "hidden_size": H, "num_layers": L, "output_activation": "sigmoid" },
 *   "state_dict": { "lstm.weight_ih_l0": [[...4H rows of F...]], "lstm.weight_hh_l0": [[...]],
 *                   "lstm.bias_ih_l0": [...4H], "lstm.bias_hh_l0": [...], ..., "head.weight": [[...H]],
 *                   "head.bias": [b] } }
 * @endcode
 * The state_dict is that of a torch module with attributes `lstm = nn.LSTM(F, H, L, batch_first=True)`
 * and `head = nn.Linear(H, 1)`: 2-D tensors as lists of rows, 1-D as lists. Numbers are written
 * with 17 significant digits (a double round-trips exactly).
 */
template <class Scalar>
[[nodiscard]] nlohmann::json to_json(const Model<Scalar>& model);

/**
 * @brief Model from to_json()'s document, or from a bare state_dict object such as
 *        `json.dump({k: v.tolist() for k, v in module.state_dict().items()})`. For a bare
 *        state_dict the architecture is inferred from the shapes and `activation` is used for
 *        the head; keys may also lack the "lstm." prefix (a state_dict of nn.LSTM alone, then
 *        "head.*" must still be present).
 * @throws phm::invalid_argument on a wrong format/version, a missing tensor, a wrong shape,
 *         or a non-finite value, naming the tensor.
 */
template <class Scalar>
[[nodiscard]] Model<Scalar> model_from_json(const nlohmann::json& doc, Activation activation = Activation::sigmoid);

/// Write to_json(model) atomically.
template <class Scalar>
void save(const Model<Scalar>& model, const std::filesystem::path& path);
/// model_from_json(read_json(path)).
template <class Scalar = double>
[[nodiscard]] Model<Scalar> load(const std::filesystem::path& path, Activation activation = Activation::sigmoid);

[[nodiscard]] const char* to_string(Activation activation) noexcept;
/// "identity" | "sigmoid". @throws phm::invalid_argument otherwise.
[[nodiscard]] Activation activation_from_string(std::string_view name);

extern template nlohmann::json to_json<double>(const Model<double>&);
extern template nlohmann::json to_json<float>(const Model<float>&);
extern template Model<double> model_from_json<double>(const nlohmann::json&, Activation);
extern template Model<float> model_from_json<float>(const nlohmann::json&, Activation);
extern template void save<double>(const Model<double>&, const std::filesystem::path&);
extern template void save<float>(const Model<float>&, const std::filesystem::path&);
extern template Model<double> load<double>(const std::filesystem::path&, Activation);
extern template Model<float> load<float>(const std::filesystem::path&, Activation);

}  // namespace phm::lstm

#endif  // PHM_LSTM_STATE_DICT_HPP
