// The format backends loaded on first use (src/io/backend.hpp; docs/io.md, "Backends"): where
// modules are searched, what is refused, and exceptions thrown inside a module caught by the core
// with the messages unchanged.
#include "../../src/io/backend.hpp"

#include <phm/io.hpp>
#include <phm/io/backends.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <typeinfo>

#include <unistd.h>

#ifdef PHM_BACKEND_TEST_MODULE_DIR  // tests/CMakeLists.txt: built with the .mat module only

namespace io = phm::io;
namespace detail = phm::io::detail;
namespace fs = std::filesystem;

namespace {

const fs::path data = fs::path(PHM_TEST_DATA_DIR) / "io";

// Sets an environment variable for one scope (the search path is read at each call).
struct ScopedEnv {
  std::string name;
  ScopedEnv(std::string n, const std::string& value) : name(std::move(n)) { ::setenv(name.c_str(), value.c_str(), 1); }
  ~ScopedEnv() { ::unsetenv(name.c_str()); }
};

fs::path empty_dir() {
  const fs::path d = fs::temp_directory_path() / ("phm_backend_test_empty_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST_CASE("backends: PHM_BACKEND_PATH first, PHM_BACKEND_PATH_ONLY leaves only it") {
  const ScopedEnv path("PHM_BACKEND_PATH", "/nonexistent/a:/nonexistent/b");
  {
    const auto dirs = detail::backend_search_path();
    REQUIRE(dirs.size() >= 3);  // the two, then the built-in folders
    CHECK(dirs[0] == fs::path("/nonexistent/a"));
    CHECK(dirs[1] == fs::path("/nonexistent/b"));
    // This test binary lives in <build>/tests: the build tree's module folder is searched.
    CHECK(std::find(dirs.begin(), dirs.end(), fs::path(PHM_BACKEND_TEST_MODULE_DIR).lexically_normal()) != dirs.end());
  }
  const ScopedEnv only("PHM_BACKEND_PATH_ONLY", "1");
  CHECK(detail::backend_search_path() == std::vector<fs::path>{"/nonexistent/a", "/nonexistent/b"});
}

TEST_CASE("backends: a missing module names the format, the file and every folder searched") {
  const fs::path empty = empty_dir();
  const detail::BackendLoad load = detail::load_backend_from(detail::Backend::hdf5, {empty, "/nonexistent/phm"});
  CHECK(load.entry == nullptr);
  CHECK_THAT(load.failure, Catch::Contains("libphm_io_hdf5.so was not found or refused") &&
                               Catch::Contains(empty.string() + " (no libphm_io_hdf5.so)") &&
                               Catch::Contains("/nonexistent/phm (no libphm_io_hdf5.so)") &&
                               Catch::Contains("PHM_BACKEND_PATH"));
  fs::remove_all(empty);
}

TEST_CASE("backends: a module of another build or ABI is refused and the search goes on") {
  const fs::path stamp = PHM_BACKEND_TEST_STALE_STAMP_DIR, abi = PHM_BACKEND_TEST_STALE_ABI_DIR;
  const detail::BackendLoad refused = detail::load_backend_from(detail::Backend::mat, {stamp, abi});
  CHECK(refused.entry == nullptr);
  CHECK_THAT(refused.failure, Catch::Contains((stamp / "libphm_io_mat.so").string() +
                                              " (refused: module of another build (stamp stale-build") &&
                                  Catch::Contains((abi / "libphm_io_mat.so").string() +
                                                  " (refused: entry table of another ABI (999/"));
  const detail::BackendLoad found = detail::load_backend_from(detail::Backend::mat, {stamp, abi, PHM_BACKEND_TEST_MODULE_DIR});
  REQUIRE(found.entry != nullptr);
  CHECK(found.file == fs::path(PHM_BACKEND_TEST_MODULE_DIR) / "libphm_io_mat.so");
  CHECK_THAT(std::string(found.entry->library), Catch::StartsWith("libmatio "));
}

TEST_CASE("backends: exceptions thrown in a module are caught by the core's types, messages unchanged") {
  // Each message is what the readers gave when linked into the core (phm before the modules).
  const auto caught = [](const fs::path& file, const io::ReadOptions& o) -> std::string {
    try {
      (void)io::read_recording(file, o);
    } catch (const phm::invalid_argument& e) {
      CHECK(typeid(e) == typeid(phm::invalid_argument));
      return e.what();
    }
    return "(nothing thrown)";
  };
  CHECK(caught(data / "not_a_mat.mat", {}) ==
        (data / "not_a_mat.mat").string() + ": not a MATLAB .mat file (v4, v5 or v7.3) or corrupt: \"" +
            (data / "not_a_mat.mat").string() + "\" does not seem to be a valid MAT file");
  io::ReadOptions ba;
  ba.variables = {"_BA_time"};
  CHECK(caught(data / "cwru_like.mat", ba) == (data / "cwru_like.mat").string() +
                                                  ": no variable named '_BA_time' nor one ending with it (present: "
                                                  "X097_DE_time, X097_FE_time, X097RPM, label)");
  CHECK(caught(data / "corrupt_heap.h5", {}) ==
        (data / "corrupt_heap.h5").string() + ": corrupt HDF5 file: the local heap at byte 680 declares "
                                               "1152921504606846976 bytes of link names, the file has 4752");
  CHECK(caught(data / "truncated.wav", {}) ==
        (data / "truncated.wav").string() + ": not a readable sound file: Error in WAV file. No 'data' chunk marker.");
  // The readers did run in the modules.
  for (const auto& s : io::backend_status()) {
    INFO(s.formats << ": " << s.failure);
    CHECK(s.loaded);
    CHECK(s.file.parent_path() == fs::path(PHM_BACKEND_TEST_MODULE_DIR).lexically_normal());
  }
}

#endif  // PHM_BACKEND_TEST_MODULE_DIR
