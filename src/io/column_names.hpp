// Internal to src/io: checks on lists of column names that stay linear in the number of names.
// A header of a 1 MB file can hold ~300,000 names, and a (0, N) `.npy` array declares N columns
// in 128 bytes: comparing every pair took tens of seconds (a fuzz_npy timeout).
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>
#include <unordered_map>
#include <utility>

namespace phm::io::detail {

/// Refuses a 2-D `.npy` array of more than 100,000 columns, naming `source` (docs/error_handling.md,
/// "Limits"): each column costs a name and bookkeeping whatever it holds, and a (0, N) array declares
/// N columns in a few bytes. Defined in npy.cpp; the whole-file and the streamed readers both call it.
void check_npy_width(std::size_t cols, std::string_view source);

/// The first name equal to an earlier one, as (earlier, later) positions — the pair a loop over
/// j with an inner loop over i < j would find first — or nothing when all names differ.
template <class Names>
[[nodiscard]] std::optional<std::pair<std::size_t, std::size_t>> first_duplicate(const Names& names) {
  std::unordered_map<std::string_view, std::size_t> seen;
  seen.reserve(names.size());
  for (std::size_t j = 0; j < names.size(); ++j) {
    const auto [it, fresh] = seen.emplace(std::string_view(names[j]), j);
    if (!fresh) return std::pair{it->second, j};
  }
  return std::nullopt;
}

}  // namespace phm::io::detail
