// The output policy (phm::io::OutputSet), the JSON limits and the resource-limit helper
// (docs/error_handling.md).
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("phm_hardening_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("OutputSet: nothing changes before commit, everything after", "[io][output]") {
  const auto d = fresh_dir("commit");
  phm::io::write_file_atomic(d / "a.txt", "old a");
  {
    phm::io::OutputSet set;
    set.add(d / "a.txt", "new a");
    set.add(d / "b.txt", "new b");
    CHECK(phm::io::read_file(d / "a.txt") == "old a");
    CHECK_FALSE(fs::exists(d / "b.txt"));
    // a failing third output: the set is abandoned, the destructor removes the temporaries
    CHECK_THROWS_AS(set.add(d / "missing" / "c.txt", "c"), phm::runtime_error);
  }
  CHECK(phm::io::read_file(d / "a.txt") == "old a");
  CHECK_FALSE(fs::exists(d / "b.txt"));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++files;
  CHECK(files == 1);  // no temporary left
  phm::io::OutputSet set;
  set.add(d / "a.txt", "new a");
  set.add(d / "b.txt", "new b");
  set.commit();
  CHECK(phm::io::read_file(d / "a.txt") == "new a");
  CHECK(phm::io::read_file(d / "b.txt") == "new b");
  fs::remove_all(d);
}

TEST_CASE("OutputSet: symlinks written through, modes kept, aliases and duplicates refused", "[io][output]") {
  const auto d = fresh_dir("links");
  phm::io::write_file_atomic(d / "real.txt", "old");
  fs::create_symlink("real.txt", d / "link.txt");
  phm::io::write_file_atomic(d / "link.txt", "new");
  CHECK(fs::is_symlink(d / "link.txt"));
  CHECK(phm::io::read_file(d / "real.txt") == "new");

  ::chmod((d / "real.txt").c_str(), 0600);
  phm::io::write_file_atomic(d / "real.txt", "newer");
  struct stat st {};
  REQUIRE(::stat((d / "real.txt").c_str(), &st) == 0);
  CHECK((st.st_mode & 07777) == 0600);

  phm::io::OutputSet set;
  set.note_input(d / "real.txt");
  CHECK_THAT(message_of([&] { set.add(d / "link.txt", "x"); }), Catch::Contains("also an input"));
  set.add(d / "other.txt", "x");
  CHECK_THAT(message_of([&] { set.add(d / "other.txt", "y"); }), Catch::Contains("written twice"));
  CHECK_THAT(message_of([&] { set.add(d, "y"); }), Catch::Contains("is a folder"));
  fs::remove_all(d);
}

TEST_CASE("OutputSet: a folder output replaces only a folder phm made", "[io][output]") {
  const auto d = fresh_dir("folders");
  fs::create_directories(d / "user");
  phm::io::write_file_atomic(d / "user" / "rec.csv", "x");
  {
    phm::io::OutputSet set;
    CHECK_THAT(message_of([&] { (void)set.add_folder(d / "user"); }), Catch::Contains("not made by phm"));
  }
  CHECK(phm::io::read_file(d / "user" / "rec.csv") == "x");
  for (int round = 0; round < 2; ++round) {  // the second round replaces the first one's folder
    phm::io::OutputSet set;
    const fs::path staging = set.add_folder(d / "report");
    phm::io::write_file_atomic(staging / "r.md", "round " + std::to_string(round));
    set.commit();
  }
  CHECK(phm::io::read_file(d / "report" / "r.md") == "round 1");
  CHECK(fs::exists(d / "report" / phm::io::folder_marker));
  fs::remove_all(d);
}

TEST_CASE("safe_file_name keeps names inside their folder", "[io][output]") {
  CHECK(phm::io::safe_file_name("M7") == "M7");
  CHECK(phm::io::safe_file_name("../escaped") == "_._escaped");
  CHECK(phm::io::safe_file_name("/etc/passwd") == "_etc_passwd");
  CHECK(phm::io::safe_file_name("") == "_");
  CHECK(phm::io::safe_file_name("..") == "_.");
  CHECK(phm::io::safe_file_name(std::string(300, 'a')).size() == 100);
}

TEST_CASE("parse_json: depth limit before the tree, numbers and messages with line, column and key", "[io][json]") {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  CHECK_THAT(message_of([&] { (void)phm::io::parse_json(deep, "d.json"); }),
             Catch::Contains("d.json: JSON nested deeper than 256 levels at line 1, column 257"));
  const std::string ok = std::string(256, '[') + std::string(256, ']');
  CHECK_NOTHROW(phm::io::parse_json(ok, "ok.json"));
  CHECK_THAT(message_of([] { (void)phm::io::parse_json("{\"a\": {\"b\": [1, 1e400]}}", "n.json"); }),
             Catch::Contains("n.json: number 1e400 at line 1, column 17 (key 'a.b[1]') is outside the range"));
  const auto broken = message_of([] { (void)phm::io::parse_json("{\"a\":\n [1, 2", "b.json"); });
  CHECK_THAT(broken, Catch::StartsWith("b.json: malformed JSON at line 2"));
  CHECK_THAT(broken, Catch::Contains("key 'a"));
  CHECK(broken.find("json.exception") == std::string::npos);
}

TEST_CASE("check_format compares the version in 64 bits", "[io][json]") {
  const auto doc = [](const std::string& v) { return phm::io::parse_json("{\"format\": \"f\", \"version\": " + v + "}", "v"); };
  CHECK(phm::io::check_format(doc("1"), "f", 1, "w") == 1);
  CHECK_THROWS_WITH(phm::io::check_format(doc("4294967297"), "f", 1, "w"), Catch::Contains("unsupported version 4294967297"));
  CHECK_THROWS_WITH(phm::io::check_format(doc("18446744073709551615"), "f", 1, "w"), Catch::Contains("unsupported version"));
  CHECK_THROWS_WITH(phm::io::check_format(doc("-1"), "f", 1, "w"), Catch::Contains("unsupported version -1"));
}

TEST_CASE("check_memory refuses with the estimate", "[core][limits]") {
  CHECK_NOTHROW(phm::check_memory(1e3, "a small thing", "hint"));
  CHECK_THROWS_WITH(phm::check_memory(1e20, "a huge thing", "use less"),
                    Catch::Contains("a huge thing would need 100 EB but this machine has") && Catch::Contains("use less"));
  CHECK(phm::format_bytes(15.2e9) == "15.2 GB");
}

namespace {

std::size_t entries_in(const fs::path& d) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  return n;
}

// Removes the fault hook however the test ends.
struct RenameFault {
  explicit RenameFault(std::function<bool(const fs::path&)> fail) {
    phm::io::set_rename_fault_for_tests(std::move(fail));
  }
  ~RenameFault() { phm::io::set_rename_fault_for_tests({}); }
  RenameFault(const RenameFault&) = delete;
  RenameFault& operator=(const RenameFault&) = delete;
};

}  // namespace

TEST_CASE("OutputSet: a rename failing in the middle of a commit restores the outputs already moved",
          "[io][output]") {
  const auto d = fresh_dir("rollback");
  phm::io::write_file_atomic(d / "a.txt", "old a");
  phm::io::write_file_atomic(d / "c.txt", "old c");
  {
    phm::io::OutputSet previous;
    const fs::path staging = previous.add_folder(d / "report");
    phm::io::write_file_atomic(staging / "r.md", "old report");
    previous.commit();
  }
  ::chmod((d / "a.txt").c_str(), 0640);
  // Outputs in order: a.txt (replaced), report/ (replaced), new.txt (created), c.txt (fails).
  for (const char* failing : {"c.txt", "new.txt", "report", "a.txt"}) {
    CAPTURE(failing);
    {
      const RenameFault fault([&](const fs::path& target) { return target.filename() == failing; });
      phm::io::OutputSet set;
      set.add(d / "a.txt", "new a");
      const fs::path staging = set.add_folder(d / "report");
      phm::io::write_file_atomic(staging / "r.md", "new report");
      set.add(d / "new.txt", "new");
      set.add(d / "c.txt", "new c");
      CHECK_THROWS_WITH(set.commit(), Catch::Contains("cannot move the finished") && Catch::Contains(failing) &&
                                          Catch::Contains("Input/output error"));
    }
    CHECK(phm::io::read_file(d / "a.txt") == "old a");
    CHECK(phm::io::read_file(d / "c.txt") == "old c");
    CHECK(phm::io::read_file(d / "report" / "r.md") == "old report");
    CHECK_FALSE(fs::exists(d / "new.txt"));
    struct stat st {};
    REQUIRE(::stat((d / "a.txt").c_str(), &st) == 0);
    CHECK((st.st_mode & 07777) == 0640);
    CHECK(entries_in(d) == 3);  // a.txt, c.txt, report: no temporary or previous version left
    CHECK(entries_in(d / "report") == 2);  // r.md and the marker
  }
  // Without a fault the same commit goes through and leaves nothing else behind.
  phm::io::OutputSet set;
  set.add(d / "a.txt", "new a");
  const fs::path staging = set.add_folder(d / "report");
  phm::io::write_file_atomic(staging / "r.md", "new report");
  set.add(d / "new.txt", "new");
  set.commit();
  CHECK(phm::io::read_file(d / "a.txt") == "new a");
  CHECK(phm::io::read_file(d / "report" / "r.md") == "new report");
  CHECK(phm::io::read_file(d / "new.txt") == "new");
  CHECK(entries_in(d) == 4);
  fs::remove_all(d);
}

TEST_CASE("OutputSet: an unwritable target is refused with the reason and nothing changes", "[io][output]") {
  // Root ignores permission bits, so the unwritable place is a path whose parent is a regular
  // file: no process, root included, can create a file there (ENOTDIR).
  const auto d = fresh_dir("unwritable");
  phm::io::write_file_atomic(d / "keep.txt", "kept");
  phm::io::write_file_atomic(d / "plain", "a regular file");
  {
    phm::io::OutputSet set;
    set.add(d / "keep.txt", "new");
    CHECK_THROWS_WITH(set.add(d / "plain" / "out.csv", "x"),
                      Catch::Contains("plain/out.csv") && Catch::Contains("is not a folder"));
  }
  CHECK(phm::io::read_file(d / "keep.txt") == "kept");
  CHECK(entries_in(d) == 2);
  if (::geteuid() != 0) {  // a read-only folder as well, where permissions apply
    fs::create_directories(d / "ro");
    ::chmod((d / "ro").c_str(), 0555);
    phm::io::OutputSet set;
    CHECK_THROWS_WITH(set.add(d / "ro" / "out.csv", "x"), Catch::Contains("Permission denied"));
    ::chmod((d / "ro").c_str(), 0755);
  }
  fs::remove_all(d);
}

// "Every refusal of an oversized request allocates nothing large": with the address space capped
// at what the process already maps + 256 MB, the requests below must still be refused with phm's
// own message. Had a reader allocated first and checked later, the allocation would fail
// (std::bad_alloc) instead. Not under AddressSanitizer, whose shadow memory needs terabytes of
// address space.
#if defined(__SANITIZE_ADDRESS__)
#define PHM_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PHM_TEST_ASAN 1
#endif
#endif

#include <fstream>
#include <phm/lstm.hpp>
#include <phm/prognostics.hpp>
#include <sys/resource.h>

namespace {

// Current virtual size of the process in bytes (/proc/self/statm, first field in pages).
std::uint64_t mapped_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t pages = 0;
  statm >> pages;
  return pages * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

class AddressSpaceCap {
 public:
  explicit AddressSpaceCap(std::uint64_t extra) {
    ::getrlimit(RLIMIT_AS, &saved_);
    rlimit capped = saved_;
    capped.rlim_cur = static_cast<rlim_t>(mapped_bytes() + extra);
    ok_ = ::setrlimit(RLIMIT_AS, &capped) == 0;
  }
  ~AddressSpaceCap() { ::setrlimit(RLIMIT_AS, &saved_); }
  AddressSpaceCap(const AddressSpaceCap&) = delete;
  AddressSpaceCap& operator=(const AddressSpaceCap&) = delete;
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  rlimit saved_{};
  bool ok_ = false;
};

}  // namespace

TEST_CASE("Refusals of oversized requests allocate nothing large", "[io][limits]") {
#ifdef PHM_TEST_ASAN
  SUCCEED("skipped: AddressSanitizer reserves more address space than any cap allows");
#else
  const auto layers = phm::io::parse_json(
      R"({"format": "phm.lstm", "version": 1, "config": {"input_size": 1, "hidden_size": 1,
          "num_layers": 10000000, "output_activation": "sigmoid"}, "state_dict": {}})",
      "layers.json");
  const auto rul = phm::io::parse_json(
      R"({"format": "phm.rul", "version": 1, "feature_names": ["a"], "options": {"level": 0.9, "samples": 1e15}})",
      "rul.json");
  const std::string deep = std::string(500000, '[') + std::string(500000, ']');
  std::string lstm_message, rul_message, deep_message;
  {
    const AddressSpaceCap cap(256u << 20);
    REQUIRE(cap.ok());
    const auto refusal = [](const std::function<void()>& f) -> std::string {
      try {
        f();
      } catch (const phm::invalid_argument& e) {
        return e.what();
      } catch (const std::bad_alloc&) {
        return "std::bad_alloc";
      }
      return "accepted";
    };
    lstm_message = refusal([&] { (void)phm::lstm::model_from_json<double>(layers); });
    rul_message = refusal([&] { (void)phm::prognostics::RulEstimator::from_json(rul); });
    deep_message = refusal([&] { (void)phm::io::parse_json(deep, "deep.json"); });
  }
  CHECK_THAT(lstm_message, Catch::Contains("num_layers"));
  CHECK_THAT(rul_message, Catch::Contains("\"samples\" must be an integer in [10, 10000000]"));
  CHECK_THAT(deep_message, Catch::Contains("deep.json: JSON nested deeper than 256 levels"));
#endif
}

// Sizes a binary file states are not trusted for an allocation (docs/error_handling.md, "Limits").
TEST_CASE("Binary readers: a size claimed by the file is checked before anything is allocated", "[io][limits]") {
  const auto d = fresh_dir("claimed_sizes");
  const auto patched = [&](const fs::path& from, const fs::path& to, const std::function<void(std::string&)>& patch) {
    std::string bytes = phm::io::read_file(from);
    patch(bytes);
    phm::io::write_file_atomic(to, bytes);
    return to;
  };
  // .npz: the central directory claims 2 GB for a stored entry of 640 bytes.
  const fs::path npz = patched(fs::path(PHM_TEST_DATA_DIR) / "io" / "arrays.npz", d / "claims.npz", [](std::string& b) {
    const auto at = b.find("PK\x01\x02");
    REQUIRE(at != std::string::npos);
    const char size[4] = {'\xf0', '\xff', '\xff', '\x7f'};  // uncompressed size 0x7ffffff0, little-endian
    b.replace(at + 24, 4, size, 4);
  });
  phm::io::ReadOptions npz_options;
  npz_options.format = phm::io::Format::npz;
  CHECK_THROWS_WITH(phm::io::read_recording(npz, npz_options),
                    Catch::Contains("claims.npz:x.npy: corrupt entry (2147483632 bytes from 640 compressed)"));
  // FLAC: STREAMINFO claims 2^36 - 1 frames for a stream of 32 (the fuzzing seed, written by libsndfile).
  const fs::path flac_seed = fs::path(PHM_TEST_DATA_DIR) / ".." / ".." / "fuzz" / "corpus" / "sound" / "stereo_i16.flac";
  const fs::path flac = patched(flac_seed, d / "claims.flac", [](std::string& b) {
    REQUIRE(b.substr(0, 4) == "fLaC");
    b[21] = static_cast<char>(static_cast<unsigned char>(b[21]) | 0x0F);  // the top 4 of 36 bits of the total
    b.replace(22, 4, "\xff\xff\xff\xff");
  });
  phm::io::ReadOptions flac_options;
  flac_options.format = phm::io::Format::flac;
  CHECK_THROWS_WITH(phm::io::read_recording(flac, flac_options),
                    Catch::Contains("claims.flac: truncated sound file (32 of 68719476735 frames read)"));
  fs::remove_all(d);
}
