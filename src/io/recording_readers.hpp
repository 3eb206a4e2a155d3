// Internal to src/io: the readers of the binary recording formats built on optional libraries
// (mat.cpp: libmatio, hdf5.cpp: libhdf5, sound.cpp: libsndfile) and what they share with the
// dispatch in formats.cpp. A library missing at build time leaves a reader that names the Debian
// package to install.
#pragma once

#include <phm/io.hpp>

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace phm::io::detail {

/// One variable or dataset of a file: rows x cols values, column-major.
struct Variable {
  std::string name;
  std::vector<double> values;
  std::size_t rows = 0, cols = 0;
};

/// Throws phm::runtime_error: reading `what` at `path` needs the Debian `package` at build time.
[[noreturn]] void missing_library(const std::filesystem::path& path, std::string_view what, std::string_view package);

/// The name a selector picks from `names`: the exact one, else the only one ending with it; else an
/// invalid_argument naming `where`, the `kind` of thing ("variable", "dataset") and the names present.
[[nodiscard]] std::string pick(const std::vector<std::string>& names, std::string_view selector, std::string_view where,
                               std::string_view kind);

/// The variable part of a column selector: "acc:2" names column 2 of variable "acc".
[[nodiscard]] std::string variable_of(const std::string& selector);

/// The table of the variables chosen by selectors, or (`all`: none given) of every variable with the
/// most rows; variables of different lengths are refused. A matrix gives columns "name:1", "name:2", ...
[[nodiscard]] Table assemble(std::vector<Variable> vars, bool all, std::string_view where);

/// The numeric variables of a MATLAB .mat file (v4, v5, v7.3), from a file or from bytes in memory.
[[nodiscard]] Table read_mat(const std::filesystem::path& path, const ReadOptions& o);
[[nodiscard]] Table read_mat_bytes(std::span<const std::byte> bytes, const std::string& where, const ReadOptions& o);

/// The datasets of an HDF5 file and its `sample_rate` attribute, from a file or an in-memory image.
[[nodiscard]] Recording read_hdf5(const std::filesystem::path& path, const ReadOptions& o);
[[nodiscard]] Recording read_hdf5_image(std::span<const std::byte> bytes, const std::string& where, const ReadOptions& o);

/// The channels and header sample rate of a WAV or FLAC file, from a file or from bytes in memory.
[[nodiscard]] Recording read_sound(const std::filesystem::path& path);
[[nodiscard]] Recording read_sound_bytes(std::span<const std::byte> bytes, const std::string& where);

}  // namespace phm::io::detail
