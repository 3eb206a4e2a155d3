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
  if (!v.is_number()) ::phm::detail::raise<invalid_argument>(where, ": \"", key, "\" must be a number, got ", v.dump());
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

inline std::vector<double> to_std(const Eigen::Ref<const Vector>& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace phm::prognostics::detail

#endif  // PHM_SRC_PROGNOSTICS_JSON_UTIL_HPP
