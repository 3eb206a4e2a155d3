// phm::io::JsonReader — reads the keys of one JSON object of a configuration, with the
// checks every reader needs, and rejects the keys nobody asked for.
//
//   JsonReader r(doc.at("lstm"), "lstm");
//   options.batch = r.integer("batch", options.batch, 1);      // "lstm.batch: must be >= 1, got 0"
//   options.lr    = r.positive("learning_rate", options.lr);
//   r.finish();                                                // "lstm.bacth: unknown key (known keys: ...)"
#ifndef PHM_IO_JSON_READER_HPP
#define PHM_IO_JSON_READER_HPP

#include <phm/core.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace phm::io {

class JsonReader {
 public:
  using json = nlohmann::json;

  /// @throws phm::invalid_argument if `object` is not a JSON object.
  JsonReader(const json& object, std::string path) : j_(object), path_(std::move(path)) {
    if (!j_.is_object()) detail::raise<invalid_argument>(path_, ": must be a JSON object, got ", shown(j_));
  }

  /// "path.key", for messages.
  [[nodiscard]] std::string at(std::string_view key) const { return path_.empty() ? std::string(key) : path_ + "." + std::string(key); }

  /// The value of `key`, or nullptr when absent; marks the key as known.
  const json* find(const std::string& key) {
    known_.insert(key);
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }

  /// A finite number in [lo, hi].
  double number(const std::string& key, double fallback, double lo = -std::numeric_limits<double>::infinity(),
                double hi = std::numeric_limits<double>::infinity()) {
    const json* v = find(key);
    if (!v) return fallback;
    if (!v->is_number()) detail::raise<invalid_argument>(at(key), ": must be a number, got ", shown(*v));
    const double x = v->get<double>();
    if (!std::isfinite(x)) detail::raise<invalid_argument>(at(key), ": must be finite, got ", x);
    if (x < lo) detail::raise<invalid_argument>(at(key), ": must be >= ", lo, ", got ", x);
    if (x > hi) detail::raise<invalid_argument>(at(key), ": must be <= ", hi, ", got ", x);
    return x;
  }
  /// A finite number > 0.
  double positive(const std::string& key, double fallback) {
    const double x = number(key, fallback);
    if (!(x > 0)) detail::raise<invalid_argument>(at(key), ": must be positive, got ", x);
    return x;
  }
  /// An integer in [lo, hi].
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
                       std::int64_t hi = std::numeric_limits<std::int64_t>::max()) {
    const json* v = find(key);
    if (!v) return fallback;
    if (!v->is_number_integer()) detail::raise<invalid_argument>(at(key), ": must be an integer, got ", shown(*v));
    const auto x = v->get<std::int64_t>();
    if (x < lo) detail::raise<invalid_argument>(at(key), ": must be >= ", lo, ", got ", x);
    if (x > hi) detail::raise<invalid_argument>(at(key), ": must be <= ", hi, ", got ", x);
    return x;
  }
  /// A non-negative integer that fits 64 bits (seeds).
  std::uint64_t seed(const std::string& key, std::uint64_t fallback) {
    const json* v = find(key);
    if (!v) return fallback;
    if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<std::int64_t>() >= 0))
      detail::raise<invalid_argument>(at(key), ": must be a non-negative integer, got ", shown(*v));
    return v->get<std::uint64_t>();
  }
  bool boolean(const std::string& key, bool fallback) {
    const json* v = find(key);
    if (!v) return fallback;
    if (!v->is_boolean()) detail::raise<invalid_argument>(at(key), ": must be true or false, got ", shown(*v));
    return v->get<bool>();
  }
  std::string text(const std::string& key, std::string fallback) {
    const json* v = find(key);
    if (!v) return fallback;
    if (!v->is_string()) detail::raise<invalid_argument>(at(key), ": must be a string, got ", shown(*v));
    return v->get<std::string>();
  }
  std::vector<std::string> texts(const std::string& key, std::vector<std::string> fallback) {
    const json* v = find(key);
    if (!v) return fallback;
    if (!v->is_array()) detail::raise<invalid_argument>(at(key), ": must be an array of strings, got ", shown(*v));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < v->size(); ++i) {
      const json& e = (*v)[i];
      if (e.is_string()) out.push_back(e.get<std::string>());
      else if (e.is_number_integer()) out.push_back(std::to_string(e.get<std::int64_t>()));
      else detail::raise<invalid_argument>(at(key), "[", i, "]: must be a string, got ", shown(e));
    }
    return out;
  }
  /// An array of finite numbers (`key[i]` named on a bad element); `fallback` when absent.
  std::vector<double> numbers(const std::string& key, std::vector<double> fallback = {}) {
    const json* v = find(key);
    return v ? numbers_of(*v, at(key)) : fallback;
  }
  /// An array of rows of finite numbers (`key[i][j]` named on a bad element); `fallback` when absent.
  std::vector<std::vector<double>> rows(const std::string& key, std::vector<std::vector<double>> fallback = {}) {
    const json* v = find(key);
    if (!v) return fallback;
    if (!v->is_array()) detail::raise<invalid_argument>(at(key), ": must be an array of rows, got ", shown(*v));
    std::vector<std::vector<double>> out;
    out.reserve(v->size());
    for (std::size_t i = 0; i < v->size(); ++i) out.push_back(numbers_of((*v)[i], at(key) + "[" + std::to_string(i) + "]"));
    return out;
  }
  /// One of `choices`.
  std::string choice(const std::string& key, std::string fallback, const std::vector<std::string>& choices) {
    std::string s = text(key, std::move(fallback));
    for (const auto& c : choices)
      if (c == s) return s;
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    detail::raise<invalid_argument>(at(key), ": unknown value \"", s, "\" (expected one of: ", list, ")");
  }

  /// Reject every key that was never asked for.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (known_.count(it.key())) continue;
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      detail::raise<invalid_argument>(at(it.key()), ": unknown key (known keys: ", list, ")");
    }
  }

  /// A short description of `j` for messages. Never dumps an array or object (a huge or deep
  /// value would cost time and stack), only names it with its size.
  static std::string shown(const json& j) {
    if (j.is_array()) return "an array of " + std::to_string(j.size()) + " elements";
    if (j.is_object()) return "an object with " + std::to_string(j.size()) + " keys";
    if (j.is_string()) {
      const auto& s = j.get_ref<const std::string&>();
      // replace: a cut inside a UTF-8 sequence must not throw
      const auto quoted = [](const std::string& t) { return json(t).dump(-1, ' ', false, json::error_handler_t::replace); };
      return s.size() > 60 ? quoted(s.substr(0, 57)) + "..." : quoted(s);
    }
    return j.dump();  // a number, a boolean or null: short
  }

 private:
  static std::vector<double> numbers_of(const json& v, const std::string& where) {
    if (!v.is_array()) detail::raise<invalid_argument>(where, ": must be an array of numbers, got ", shown(v));
    std::vector<double> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const json& e = v[i];
      if (!e.is_number()) detail::raise<invalid_argument>(where, "[", i, "]: must be a number, got ", shown(e));
      const double x = e.get<double>();
      if (!std::isfinite(x)) detail::raise<invalid_argument>(where, "[", i, "]: must be finite, got ", x);
      out.push_back(x);
    }
    return out;
  }

  const json& j_;
  std::string path_;
  std::set<std::string> known_;
};

}  // namespace phm::io

#endif  // PHM_IO_JSON_READER_HPP
