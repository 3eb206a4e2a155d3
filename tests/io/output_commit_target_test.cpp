// The output policy (docs/error_handling.md): a user's folder is never replaced. The target is
// checked when an output is staged and again at commit, so a target that became a folder (or a
// folder phm did not make) between staging and commit is refused, the folder left as it is.
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("phm_commit_target_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t entries_in(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

TEST_CASE("OutputSet::commit: a file target that became an empty folder after staging is refused, not replaced",
          "[io][unit][output]") {
  const fs::path dir = fresh_dir("file");
  const fs::path target = dir / "out.csv";
  {
    phm::io::OutputSet set;
    set.add(target, "a\n1\n");
    fs::create_directory(target);  // a user's folder appears where the file goes
    REQUIRE_THROWS_WITH(set.commit(), Catch::Contains("out.csv") && Catch::Contains("is a folder"));
  }
  CHECK(fs::is_directory(target));
  CHECK(fs::is_empty(target));
  CHECK(entries_in(dir) == 1);  // no temporary, no kept previous version
  fs::remove_all(dir);
}

TEST_CASE("OutputSet::commit: a folder target that became a user's folder after staging is refused",
          "[io][unit][output]") {
  const fs::path dir = fresh_dir("folder");
  const fs::path target = dir / "report";
  {
    phm::io::OutputSet set;
    const fs::path staged = set.add_folder(target);
    std::ofstream(staged / "table.csv") << "a\n1\n";
    fs::create_directory(target);
    std::ofstream(target / "mine.txt") << "keep me\n";
    REQUIRE_THROWS_WITH(set.commit(), Catch::Contains("report") && Catch::Contains("was not made by phm"));
  }
  CHECK(fs::exists(target / "mine.txt"));
  CHECK_FALSE(fs::exists(target / "table.csv"));
  CHECK(entries_in(target) == 1);
  CHECK(entries_in(dir) == 1);
  fs::remove_all(dir);
}
