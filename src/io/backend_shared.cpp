// What the binary readers (mat.cpp, hdf5.cpp, sound.cpp) share with each other and with the
// dispatch: selecting variables by name or suffix and assembling them into a table. In its own
// file so that a backend module (docs/io.md, "Backends") links only this part of formats.
#include "recording_readers.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace phm::io {
namespace detail {

void missing_library(const std::filesystem::path& path, std::string_view what, std::string_view package) {
  detail::raise<runtime_error>(path.string(), ": reading ", what, " needs a library this phm was built without (install "
                               "the Debian package ", package, " and rebuild)");
}

namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::string pick(const std::vector<std::string>& names, std::string_view selector, std::string_view where,
                 std::string_view kind) {
  if (std::find(names.begin(), names.end(), selector) != names.end()) return std::string(selector);
  std::vector<std::string> hits;
  for (const auto& n : names)
    if (n.size() > selector.size() && std::string_view(n).ends_with(selector)) hits.push_back(n);
  if (hits.size() == 1) return hits.front();
  if (hits.empty())
    detail::raise<invalid_argument>(where, ": no ", kind, " named '", selector, "' nor one ending with it (present: ",
                                    join(names), ")");
  detail::raise<invalid_argument>(where, ": '", selector, "' matches several ", kind, "s (", join(hits),
                                  "); give the full name");
}

namespace {

// Columns of one variable (rows x cols, column-major values) added to `t`.
void add_variable(Table& t, const std::string& name, const std::vector<double>& values, std::size_t rows,
                  std::size_t cols) {
  if (cols == 1) {
    t.add_column(name, Eigen::Map<const Vector>(values.data(), static_cast<Index>(rows)));
    return;
  }
  for (std::size_t j = 0; j < cols; ++j)
    t.add_column(name + ":" + std::to_string(j + 1),
                 Eigen::Map<const Vector>(values.data() + j * rows, static_cast<Index>(rows)));
}

}  // namespace

std::string variable_of(const std::string& selector) {
  const auto colon = selector.rfind(':');
  if (colon == std::string::npos || colon + 1 == selector.size()) return selector;
  for (std::size_t i = colon + 1; i < selector.size(); ++i)
    if (selector[i] < '0' || selector[i] > '9') return selector;
  return selector.substr(0, colon);
}

Table assemble(std::vector<Variable> vars, bool all, std::string_view where) {
  if (all) {
    // An N x 0 variable holds no channel, whatever N it declares (fuzz_hdf5: 5.6e14 x 0).
    std::erase_if(vars, [](const Variable& v) { return v.cols == 0; });
    std::size_t longest = 0;
    for (const auto& v : vars) longest = std::max(longest, v.rows);
    std::erase_if(vars, [&](const Variable& v) { return v.rows != longest || longest < 2; });
    if (vars.empty()) detail::raise<invalid_argument>(where, ": no numeric variable with more than one sample");
  }
  Table t;
  for (const auto& v : vars) {
    if (!t.names().empty() && v.rows != t.rows())
      detail::raise<invalid_argument>(where, ": variable '", v.name, "' has ", v.rows, " samples but '", t.names().front(),
                                      "' has ", t.rows(), "; read them separately");
    add_variable(t, v.name, v.values, v.rows, v.cols);
  }
  return t;
}

}  // namespace detail

}  // namespace phm::io
