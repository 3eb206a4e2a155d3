// The MPI executor loaded on first use (phm/sweep/mpi_module.hpp; docs/sweep.md, "Building"): the
// core maps no MPI library until the module is asked for, and the executor called through the
// module gives the records the thread executor gives, with a sink's exception crossing back as the
// core's own type and message.
#include <phm/sweep.hpp>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

namespace {

// Whether a shared object named `name` (e.g. "libmpi.so") is mapped into this process now.
bool mapped(const std::string& name) {
  std::ifstream maps("/proc/self/maps");
  std::stringstream text;
  text << maps.rdbuf();
  return text.str().find("/" + name) != std::string::npos;
}

phm::sweep::PointRecord square(std::size_t i) {
  phm::sweep::PointRecord r;
  r.index = i;
  r.ok = i % 3 != 2;
  if (r.ok) r.cells = {std::to_string(i * i), phm::detail::concat("x", i)};
  else r.error = phm::detail::concat("point ", i, " refused");
  return r;
}

}  // namespace

TEST_CASE("mpi module: launched_by_mpi reads the launchers' environment", "[sweep][mpi]") {
  if (phm::sweep::launched_by_mpi()) {
    WARN("this test process runs under an MPI launcher: not checked");
    return;
  }
  ::setenv("PMI_RANK", "0", 1);
  CHECK(phm::sweep::launched_by_mpi());
  ::unsetenv("PMI_RANK");
  CHECK_FALSE(phm::sweep::launched_by_mpi());
}

#ifdef PHM_MPI_TEST_MODULE_DIR  // tests/CMakeLists.txt: built with the MPI module

TEST_CASE("mpi module: nothing of MPI is mapped until the module is asked for", "[sweep][mpi]") {
  REQUIRE_FALSE(mapped("libmpi.so"));
  REQUIRE_FALSE(mapped("libphm_sweep_mpi.so"));
  std::size_t records = 0;
  phm::sweep::ThreadExecutor(2).run({0, 1, 2, 3}, square, [&](phm::sweep::PointRecord&&) { ++records; });
  CHECK(records == 4);
  CHECK_FALSE(mapped("libmpi.so"));  // a run on threads does not need it

  const phm::sweep::MpiModuleStatus s = phm::sweep::mpi_module_status();
  INFO(s.failure);
  REQUIRE(s.loaded);
  CHECK(s.module == "libphm_sweep_mpi.so");
  CHECK(s.file == (std::filesystem::path(PHM_MPI_TEST_MODULE_DIR) / "libphm_sweep_mpi.so").lexically_normal());
  CHECK_FALSE(s.library.empty());
  CHECK(s.library.find('\n') == std::string::npos);
  CHECK(mapped("libphm_sweep_mpi.so"));
  CHECK(mapped("libmpi.so"));
}

// Hidden: MPI_Init runs once per process and Open MPI's own allocations would trip LeakSanitizer;
// tests/CMakeLists.txt runs it in a process of its own with detect_leaks=0.
TEST_CASE("mpi module: one rank gives the thread executor's records, a sink's exception crosses back",
          "[.mpi_run]") {
  const std::vector<std::size_t> todo{4, 0, 7, 2, 5, 1};
  std::map<std::size_t, phm::sweep::PointRecord> threads, ranks;
  phm::sweep::ThreadExecutor(2).run(todo, square, [&](phm::sweep::PointRecord&& r) { threads[r.index] = std::move(r); });

  phm::sweep::MpiModuleExecutor mpi(2);
  CHECK(mpi.size() == 1);
  CHECK(mpi.rank() == 0);
  CHECK(mpi.writes());
  // The sink keeps every record and fails on the last one, as a full disk would.
  const auto sink = [&](phm::sweep::PointRecord&& r) {
    ranks[r.index] = std::move(r);
    if (ranks.size() == todo.size()) throw phm::runtime_error(phm::detail::concat("sink: disk full after ", ranks.size()));
  };
  std::string caught = "(nothing thrown)";
  try {
    mpi.run(todo, square, sink);
  } catch (const phm::runtime_error& e) {
    CHECK(typeid(e) == typeid(phm::runtime_error));
    caught = e.what();
  }
  CHECK(caught == "sink: disk full after 6");
  REQUIRE(ranks.size() == threads.size());
  for (const auto& [index, t] : threads) {
    const auto& r = ranks.at(index);
    CHECK(r.ok == t.ok);
    CHECK(r.error == t.error);
    CHECK(r.cells == t.cells);
    CHECK(r.rank == 0);
  }
}

#endif  // PHM_MPI_TEST_MODULE_DIR
