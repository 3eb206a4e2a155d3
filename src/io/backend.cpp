// The loader of the format backends (backend.hpp; docs/io.md, "Backends").
#include "backend.hpp"

#include "backend_stamp.hpp"  // configured by CMake: build stamp and module folders

#include <phm/core/version.hpp>
#include <phm/io/backends.hpp>

#include <array>
#include <initializer_list>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string_view>
#include <system_error>

#include <dlfcn.h>

namespace phm::io {

namespace detail {

const BackendDescription& describe(Backend b) noexcept {
  static const std::array<BackendDescription, backend_count> all{{
      {".mat", "libphm_io_mat.so", "MATLAB .mat files", "libmatio-dev", PHM_BACKEND_BUILT_MAT != 0},
      {".h5/.hdf5", "libphm_io_hdf5.so", "HDF5 files", "libhdf5-dev", PHM_BACKEND_BUILT_HDF5 != 0},
      {".wav/.flac", "libphm_io_sound.so", "WAV/FLAC files", "libsndfile1-dev", PHM_BACKEND_BUILT_SOUND != 0},
  }};
  return all[static_cast<std::size_t>(b)];
}

namespace {

// Any address inside the binary that holds the core: dladdr names that binary.
const char anchor = 0;

std::filesystem::path binary_holding_core() {
  Dl_info info{};
  std::filesystem::path binary;
  if (::dladdr(&anchor, &info) != 0 && info.dli_fname != nullptr && std::strchr(info.dli_fname, '/') != nullptr)
    binary = info.dli_fname;
  else  // the main program's own map has no name in glibc
    binary = "/proc/self/exe";
  std::error_code ec;
  const std::filesystem::path real = std::filesystem::canonical(binary, ec);
  return ec ? std::filesystem::path{} : real;
}

bool env_set(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' && std::string_view(v) != "0";
}

// One folder: the accepted table, or why not (appended to `why`).
const void* try_folder(const ModuleSpec& spec, const std::filesystem::path& file, std::string& why) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    why += file.parent_path().string() + " (no " + file.filename().string() + ")";
    return nullptr;
  }
  // RTLD_NOW: a missing third-party library or symbol shows here, not at the first call.
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | (spec.global ? RTLD_GLOBAL : RTLD_LOCAL));
  if (handle == nullptr) {
    const char* err = ::dlerror();
    why += file.string() + " (cannot be loaded: " + (err ? err : "unknown dlopen error") + ")";
    return nullptr;
  }
  const void* table = nullptr;
  std::string reason = "no symbol " + std::string(spec.symbol);
  if (void* symbol = ::dlsym(handle, spec.symbol)) reason = spec.accept(symbol, table);
  if (reason.empty()) return table;  // stays loaded for the life of the process
  ::dlclose(handle);
  why += file.string() + " (refused: " + reason + ")";
  return nullptr;
}

}  // namespace

std::vector<std::filesystem::path> backend_search_path() {
  std::vector<std::filesystem::path> dirs;
  auto add = [&](const std::filesystem::path& d) {
    if (d.empty()) return;
    const std::filesystem::path n = d.lexically_normal();
    for (const auto& seen : dirs)
      if (seen == n) return;
    dirs.push_back(n);
  };
  if (const char* list = std::getenv("PHM_BACKEND_PATH")) {
    std::string_view rest(list);
    while (!rest.empty()) {
      const auto colon = rest.find(':');
      add(std::filesystem::path(std::string(rest.substr(0, colon))));
      rest = colon == std::string_view::npos ? std::string_view{} : rest.substr(colon + 1);
    }
  }
  if (env_set("PHM_BACKEND_PATH_ONLY")) return dirs;
  if (const auto binary = binary_holding_core(); !binary.empty())
    for (const char* relative : PHM_BACKEND_RELATIVE_DIRS) add(binary.parent_path() / relative);
  add(PHM_BACKEND_INSTALL_DIR);
  add(PHM_BACKEND_BUILD_DIR);
  return dirs;
}

std::string build_refusal(const char* phm_version, const char* build_stamp) {
  if (phm_version == nullptr || build_stamp == nullptr) return "entry table without version or build stamp";
  if (std::string_view(phm_version) != phm::version_string())
    return std::string("module of phm ") + phm_version + ", this is phm " + phm::version_string();
  if (std::string_view(build_stamp) != PHM_BACKEND_BUILD_STAMP)
    return std::string("module of another build (stamp ") + build_stamp + ", this build " + PHM_BACKEND_BUILD_STAMP + ")";
  return "";
}

ModuleLoad load_module_from(const ModuleSpec& spec, const std::vector<std::filesystem::path>& dirs) {
  ModuleLoad out;
  std::string why;
  for (const auto& dir : dirs) {
    if (!why.empty()) why += "; ";
    const std::filesystem::path file = dir / spec.file;
    if (const void* table = try_folder(spec, file, why)) {
      out.table = table;
      out.file = file;
      return out;
    }
  }
  out.failure = std::string("the backend module ") + spec.file + " was not found or refused; searched: " +
                (why.empty() ? std::string("no folder (PHM_BACKEND_PATH_ONLY set, PHM_BACKEND_PATH empty)") : why) +
                " (set PHM_BACKEND_PATH to the folder that holds it; docs/io.md, \"Backends\")";
  return out;
}

BackendLoad load_backend_from(Backend b, const std::vector<std::filesystem::path>& dirs) {
  const BackendDescription& d = describe(b);
  BackendLoad out;
  if (!d.built) {
    out.failure = std::string("this phm was built without ") + d.package + " (install it and rebuild)";
    return out;
  }
  const ModuleLoad load = load_module_from(ModuleSpec{d.file, backend_entry_symbol, false,
                                                     accept_table<BackendEntry, backend_abi, layout_signature,
                                                                  readers_set<BackendEntry>>}, dirs);
  out.entry = static_cast<const BackendEntry*>(load.table);
  out.file = load.file;
  out.failure = load.failure;
  return out;
}

const BackendLoad& backend_load(Backend b) {
  static std::array<std::once_flag, backend_count> once;
  static std::array<BackendLoad, backend_count> loads;
  const auto i = static_cast<std::size_t>(b);
  std::call_once(once[i], [&] { loads[i] = load_backend_from(b, backend_search_path()); });
  return loads[i];
}

namespace {

constexpr const char* npz_module_file = "libphm_io_npz.so";

const ModuleLoad& npz_load() {
  static std::once_flag once;
  static ModuleLoad load;
  std::call_once(once, [] {
    if (PHM_BACKEND_BUILT_NPZ == 0) {
      load.failure = "this phm was built without libzip-dev (install it and rebuild)";
      return;
    }
    load = load_module_from(ModuleSpec{npz_module_file, npz_entry_symbol, false,
                                           accept_table<NpzEntry, npz_abi, npz_layout_signature, readers_set<NpzEntry>>}, backend_search_path());
  });
  return load;
}

}  // namespace

const NpzEntry& npz_backend(const std::string& where) {
  const ModuleLoad& load = npz_load();
  if (load.table == nullptr) detail::raise<runtime_error>(where, ": reading NumPy .npz archives (.npz): ", load.failure);
  return *static_cast<const NpzEntry*>(load.table);
}

const BackendEntry& backend(Backend b, const std::string& where) {
  const BackendLoad& load = backend_load(b);
  if (load.entry == nullptr) {
    const BackendDescription& d = describe(b);
    detail::raise<runtime_error>(where, ": reading ", d.what, " (", d.extensions, "): ", load.failure);
  }
  return *load.entry;
}

}  // namespace detail

std::vector<BackendStatus> backend_status() {
  std::vector<BackendStatus> out;
  for (const auto b : {detail::Backend::mat, detail::Backend::hdf5, detail::Backend::sound}) {
    const auto& d = detail::describe(b);
    const auto& load = detail::backend_load(b);
    BackendStatus s;
    s.formats = d.extensions;
    s.module = d.file;
    if (load.entry != nullptr) {
      s.loaded = true;
      s.library = load.entry->library;
      s.file = load.file;
    } else {
      s.failure = load.failure;
    }
    out.push_back(std::move(s));
  }
  BackendStatus npz;
  npz.formats = ".npz";
  npz.module = detail::npz_module_file;
  if (const auto& load = detail::npz_load(); load.table != nullptr) {
    npz.loaded = true;
    npz.library = static_cast<const detail::NpzEntry*>(load.table)->library;
    npz.file = load.file;
  } else {
    npz.failure = load.failure;
  }
  out.push_back(std::move(npz));
  return out;
}

}  // namespace phm::io
