// Internal JSON helpers of phm::prognostics: vectors and checked reads naming the key.
#ifndef PHM_SRC_PROGNOSTICS_JSON_UTIL_HPP
#define PHM_SRC_PROGNOSTICS_JSON_UTIL_HPP

#include <phm/core.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace phm::prognostics::detail {

// JSON has no infinity: +inf is written as the string "inf".
inline nlohmann::json number_to_json(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

inline nlohmann::json vector_to_json(const Eigen::Ref<const Vector>& v) {
  auto out = nlohmann::json::array();
  for (Index i = 0; i < v.size(); ++i) out.push_back(number_to_json(v[i]));
  return out;
}

inline const nlohmann::json& member(const nlohmann::json& j, const char* key, const char* where) {
  if (!j.is_object() || !j.contains(key))
    ::phm::detail::raise<invalid_argument>(where, ": missing key \"", key, "\"");
  return j.at(key);
}

inline double number_from_json(const nlohmann::json& v, const char* key, const char* where) {
  if (v.is_string()) {
    const auto s = v.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  if (!v.is_number()) ::phm::detail::raise<invalid_argument>(where, ": \"", key, "\" must be a number, got ",
                                                     v.is_structured() ? std::string(v.type_name()) : v.dump());
  return v.get<double>();
}

inline double read_number(const nlohmann::json& j, const char* key, const char* where) {
  return number_from_json(member(j, key, where), key, where);
}

inline Vector read_vector(const nlohmann::json& j, const char* key, const char* where) {
  const auto& a = member(j, key, where);
  if (!a.is_array()) ::phm::detail::raise<invalid_argument>(where, ": \"", key, "\" must be an array");
  Vector v(static_cast<Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<Index>(i)] = number_from_json(a[i], key, where);
  return v;
}

// Upper bound of Monte-Carlo sample and particle counts read from a model file: a prediction holds
// a few vectors of that many doubles, so 10^7 (a few hundred MB) is the most a file may ask for.
inline constexpr Index max_monte_carlo_samples = 10'000'000;

// An integer count in [lo, hi], checked before the conversion (a double such as 1e300 has no Index).
inline Index read_count(const nlohmann::json& j, const char* key, const char* where, Index lo, Index hi) {
  const double x = read_number(j, key, where);
  if (!(x >= static_cast<double>(lo) && x <= static_cast<double>(hi)) || x != std::floor(x))
    ::phm::detail::raise<invalid_argument>(where, ": \"", key, "\" must be an integer in [", lo, ", ", hi, "], got ", x);
  return static_cast<Index>(x);
}

// Checked reads of the other JSON types: a wrong type names the key, never a bare nlohmann message.
inline std::string read_text(const nlohmann::json& j, const char* key, const char* where) {
  const auto& v = member(j, key, where);
  if (!v.is_string()) ::phm::detail::raise<invalid_argument>(where, ": \"", key, "\" must be a string, got ", v.type_name());
  return v.get<std::string>();
}

inline bool read_bool(const nlohmann::json& j, const char* key, const char* where) {
  const auto& v = member(j, key, where);
  if (!v.is_boolean()) ::phm::detail::raise<invalid_argument>(where, ": \"", key, "\" must be true or false, got ", v.type_name());
  return v.get<bool>();
}

// A seed or a step counter: a non-negative integer that fits 64 bits.
inline std::uint64_t read_unsigned(const nlohmann::json& j, const char* key, const char* where) {
  const auto& v = member(j, key, where);
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0))
    ::phm::detail::raise<invalid_argument>(where, ": \"", key, "\" must be a non-negative integer, got ", v.type_name());
  return v.get<std::uint64_t>();
}

inline std::vector<std::string> read_texts(const nlohmann::json& j, const char* key, const char* where) {
  const auto& a = member(j, key, where);
  if (!a.is_array()) ::phm::detail::raise<invalid_argument>(where, ": \"", key, "\" must be an array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_string())
      ::phm::detail::raise<invalid_argument>(where, ": \"", key, "\"[", i, "] must be a string, got ", a[i].type_name());
    out.push_back(a[i].get<std::string>());
  }
  return out;
}

inline std::vector<double> to_std(const Eigen::Ref<const Vector>& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace phm::prognostics::detail

#endif  // PHM_SRC_PROGNOSTICS_JSON_UTIL_HPP
