// Internal to src/io: the format backends loaded on first use (docs/io.md, "Backends").
//
// The readers that need a large third-party library (mat.cpp: libmatio + zlib, hdf5.cpp: libhdf5,
// sound.cpp: libsndfile) are built as MODULE libraries libphm_io_<name>.so that alone link their
// library. The core dlopens a module the first time its format is read and calls it through one
// versioned entry table: `extern "C" phm_io_backend_entry()` returns a BackendEntry. A program
// that reads only CSV or .npy never maps libhdf5, libcurl, the sndfile codecs, ...
//
// The table crosses a shared-object boundary, so the core accepts a module only if it comes from
// the same build: same ABI number and table size (checked first, before any other field is read),
// same phm version, same build stamp (compiler, flags, build tree; configured by CMake) and the
// same sizes of the types passed by reference (layout_signature). Anything else is refused and the
// search goes on.
#pragma once

#include "recording_readers.hpp"

#include <phm/io/npy.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace phm::io::detail {

/// Bumped whenever BackendEntry changes: a module of another ABI is refused before its fields are read.
inline constexpr std::uint32_t backend_abi = 1;

/// The sizes of what crosses the boundary by reference, in one number (a changed member of Table,
/// Recording, ReadOptions or of the standard types between a core and a module of one version).
[[nodiscard]] constexpr std::uint64_t layout_signature() noexcept {
  return (std::uint64_t{sizeof(Table)} << 48) ^ (std::uint64_t{sizeof(Recording)} << 32) ^
         (std::uint64_t{sizeof(ReadOptions)} << 16) ^ (std::uint64_t{sizeof(std::filesystem::path)} << 8) ^
         std::uint64_t{sizeof(std::string)};
}

/// What a module exports. The first two fields stay in place in every ABI.
struct BackendEntry {
  std::uint32_t abi;         ///< backend_abi of the module's build
  std::uint32_t entry_size;  ///< sizeof(BackendEntry) of the module's build
  const char* phm_version;   ///< phm::version_string()
  const char* build_stamp;   ///< PHM_BACKEND_BUILD_STAMP (backend_stamp.hpp, configured by CMake)
  std::uint64_t layout;      ///< layout_signature()
  const char* library;       ///< the third-party library and its run-time version, e.g. "libmatio 1.5.23"
  /// The reader of a file and of bytes in memory (`where` names them in messages).
  Recording (*read_file)(const std::filesystem::path& path, const ReadOptions& options);
  Recording (*read_bytes)(std::span<const std::byte> bytes, const std::string& where, const ReadOptions& options);
};

/// The module exporting BackendEntry; the core looks it up with dlsym.
inline constexpr const char* backend_entry_symbol = "phm_io_backend_entry";

/// The .npz module libphm_io_npz.so (src/io/npz.cpp, libzip) has a table of its own: it gives the
/// arrays of io::read_npz, which io::read_recording then turns into a table like any caller.
using NpzArrays = std::vector<std::pair<std::string, NpyArray>>;
inline constexpr std::uint32_t npz_abi = 1;
[[nodiscard]] constexpr std::uint64_t npz_layout_signature() noexcept {
  return (std::uint64_t{sizeof(NpyArray)} << 48) ^ (std::uint64_t{sizeof(NpzArrays::value_type)} << 32) ^
         (std::uint64_t{sizeof(NpzArrays)} << 16) ^ (std::uint64_t{sizeof(std::filesystem::path)} << 8) ^
         std::uint64_t{sizeof(std::string)};
}
struct NpzEntry {
  std::uint32_t abi;         ///< npz_abi of the module's build
  std::uint32_t entry_size;  ///< sizeof(NpzEntry) of the module's build
  const char* phm_version;
  const char* build_stamp;
  std::uint64_t layout;      ///< npz_layout_signature()
  const char* library;       ///< "libzip 1.9.2"
  NpzArrays (*read_file)(const std::filesystem::path& path);
  NpzArrays (*read_bytes)(std::span<const std::byte> bytes, std::string_view source);
};
inline constexpr const char* npz_entry_symbol = "phm_io_npz_entry";

/// The readers of src/io/npz.cpp (in the module only).
[[nodiscard]] NpzArrays read_npz_file(const std::filesystem::path& path);
[[nodiscard]] NpzArrays read_npz_bytes(std::span<const std::byte> bytes, std::string_view source);

/// The .npz module from backend_search_path(), searched once per process (thread-safe).
/// @throws phm::runtime_error naming `where`, the format, the module file and the places searched.
[[nodiscard]] const NpzEntry& npz_backend(const std::string& where);

/// The modules of this build.
enum class Backend { mat, hdf5, sound };
inline constexpr std::size_t backend_count = 3;

/// What the core knows of a module without loading it.
struct BackendDescription {
  const char* extensions;  ///< ".mat", ".h5/.hdf5", ".wav/.flac": names the format in messages
  const char* file;        ///< libphm_io_mat.so
  const char* what;        ///< "MATLAB .mat files"
  const char* package;     ///< the Debian package of the third-party library (-dev)
  bool built;              ///< false: the library was missing at build time, no module exists
};
[[nodiscard]] const BackendDescription& describe(Backend b) noexcept;

/// The outcome of one search: the entry and the file it came from, or (entry null) why not, one line
/// naming every place searched and what was wrong there.
struct BackendLoad {
  const BackendEntry* entry = nullptr;
  std::filesystem::path file;
  std::string failure;
};

/// The generic part of the loader, shared with the MPI executor's module (src/sweep/mpi_module.hpp):
/// a kind of module is its file name, its entry symbol, how it is opened and how its table is checked.
struct ModuleSpec {
  const char* file;    ///< libphm_io_mat.so, libphm_sweep_mpi.so
  const char* symbol;  ///< the one exported entry function
  /// RTLD_GLOBAL instead of RTLD_LOCAL: only for a module whose library loads plugins of its own that
  /// need its symbols (Open MPI), never for the format backends.
  bool global;
  /// Calls the entry function found at `entry_function` and sets `table` to what it returned;
  /// returns why the table is refused, "" when it is accepted.
  std::string (*accept)(void* entry_function, const void*& table);
};

/// The outcome of one search for a module of any kind (BackendLoad with an untyped table).
struct ModuleLoad {
  const void* table = nullptr;
  std::filesystem::path file;
  std::string failure;
};

/// Searches `dirs` for `spec.file` now (no cache) and keeps the first module accepted loaded (never
/// unloaded). Never throws: the failure names every folder and what was wrong there, and PHM_BACKEND_PATH.
[[nodiscard]] ModuleLoad load_module_from(const ModuleSpec& spec, const std::vector<std::filesystem::path>& dirs);

/// Why a module with this phm version and build stamp is not of this build ("" when it is).
[[nodiscard]] std::string build_refusal(const char* phm_version, const char* build_stamp);

/// The checks every entry table starts with, in this order: ABI number and table size (before any
/// other field is read: a table of another ABI may be shorter), then version and build stamp, then
/// the layout signature. `Entry` has the members abi, entry_size, phm_version, build_stamp, layout.
template <class Entry>
[[nodiscard]] std::string header_refusal(const Entry* e, std::uint32_t abi, std::uint64_t layout) {
  if (e == nullptr) return "its entry function returned no table";
  if (e->abi != abi || e->entry_size != sizeof(Entry))
    return "entry table of another ABI (" + std::to_string(e->abi) + "/" + std::to_string(e->entry_size) +
           " bytes, this phm " + std::to_string(abi) + "/" + std::to_string(sizeof(Entry)) + ")";
  if (std::string why = build_refusal(e->phm_version, e->build_stamp); !why.empty()) return why;
  if (e->layout != layout) return "module built with other type layouts";
  return "";
}

/// The entry function at `address` (from dlsym) called: POSIX lets a dlsym address be called as a function.
template <class Table>
[[nodiscard]] const Table* call_entry(void* address) {
  using Function = const Table* (*)();
  Function function{};
  static_assert(sizeof(function) == sizeof(address));
  std::memcpy(&function, &address, sizeof(address));
  return function();
}

/// ModuleSpec::accept for a table type: calls the entry function, then header_refusal with `abi`
/// and `layout()`, then `complete` (every pointer the core calls is set).
template <class Entry, std::uint32_t abi, std::uint64_t (*layout)() noexcept, bool (*complete)(const Entry&) noexcept>
[[nodiscard]] std::string accept_table(void* entry_function, const void*& table) {
  const Entry* e = call_entry<Entry>(entry_function);
  table = e;
  std::string why = header_refusal(e, abi, layout());
  if (why.empty() && !complete(*e)) why = "entry table incomplete";
  return why;
}

/// The completeness of a reader table (BackendEntry, NpzEntry).
template <class Entry>
[[nodiscard]] bool readers_set(const Entry& e) noexcept {
  return e.read_file != nullptr && e.read_bytes != nullptr && e.library != nullptr;
}

/// The folders searched for modules, in order (docs/io.md, "Backends"): PHM_BACKEND_PATH (a `:` list);
/// unless PHM_BACKEND_PATH_ONLY is set to a non-empty value other than 0, then the folders relative to
/// the binary that holds this code (dladdr: the executable or the Python extension), the configured
/// install folder and this build tree's module folder.
[[nodiscard]] std::vector<std::filesystem::path> backend_search_path();

/// Searches `dirs` for the module of `b` now (no cache) and keeps the first one accepted loaded.
/// Never throws: a failure is described in BackendLoad::failure.
[[nodiscard]] BackendLoad load_backend_from(Backend b, const std::vector<std::filesystem::path>& dirs);

/// The module of `b` from backend_search_path(), searched once per process (thread-safe).
/// @throws phm::runtime_error naming `where`, the format, the module file and the places searched.
[[nodiscard]] const BackendEntry& backend(Backend b, const std::string& where);

/// The cached search of `b` (loads it if not done yet); never throws.
[[nodiscard]] const BackendLoad& backend_load(Backend b);

}  // namespace phm::io::detail

/// Defined by each module (src/io/backends/*_module.cpp); the only symbol a module exports.
extern "C" __attribute__((visibility("default"))) const phm::io::detail::BackendEntry* phm_io_backend_entry();
/// The .npz module's (src/io/backends/npz_module.cpp).
extern "C" __attribute__((visibility("default"))) const phm::io::detail::NpzEntry* phm_io_npz_entry();
