// Shared by the .mat refusal tests (mat_header_test.cpp, mat_sizes_test.cpp): the fixtures of
// tests/data/io/ and one check that a refusal comes with the same message from the path reader and
// from the bytes reader.
#pragma once

#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace phm_mat_test {

inline std::filesystem::path fixture(const char* name) {
  return std::filesystem::path(PHM_TEST_DATA_DIR) / "io" / name;
}

inline std::vector<std::byte> bytes_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) out[i] = static_cast<std::byte>(raw[i]);
  return out;
}

inline phm::io::Table from_memory(const char* name) {
  phm::io::ReadOptions options;
  options.format = phm::io::Format::mat;
  return phm::io::read_recording(bytes_of(fixture(name)), options, name).table;
}

inline void require_refused(const char* name, const std::string& message) {
  INFO(name);
  REQUIRE_THROWS_AS(phm::io::read_table(fixture(name)), phm::invalid_argument);
  REQUIRE_THROWS_WITH(phm::io::read_table(fixture(name)), Catch::Contains(message));
  REQUIRE_THROWS_WITH(from_memory(name), Catch::Contains(message));
}

}  // namespace phm_mat_test
