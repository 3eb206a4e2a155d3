// Shared body of the libFuzzer targets (fuzz/README.md): the bytes go through the same entry
// point as a file given to the tool, and every refusal must be one of phm's exceptions. Anything
// else — a crash, a sanitizer report, a leak, another exception type — is a finding.
#ifndef PHM_FUZZ_COMMON_HPP
#define PHM_FUZZ_COMMON_HPP

#include <phm/core.hpp>
#include <phm/io.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

// phm's resource limits (core/limits.hpp) are checked against PHM_MEMORY_LIMIT: 500 MB keeps every
// request phm accepts well inside libFuzzer's -rss_limit_mb=2048 (scripts/fuzz), so a request
// that is too big must be refused by phm's own checks, never reach the fuzzer's out-of-memory
// detector. Each target includes this header from its single source file.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ::setenv("PHM_MEMORY_LIMIT", "500000000", 1);
  return 0;
}

namespace phm::fuzz {

/// Parse `data` as a JSON file would be and hand the document to `interpret`. Only phm's
/// exceptions are expected; in_json_file() turns nlohmann's into phm::invalid_argument, so a raw
/// nlohmann exception escaping (a reader that forgot a check) aborts the run as a finding.
template <class Interpret>
int run_json(const std::uint8_t* data, std::size_t size, Interpret&& interpret) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json doc = io::parse_json(text, "fuzz.json");
    io::in_json_file("fuzz.json", [&] {
      interpret(doc);
      return 0;
    });
  } catch (const phm::invalid_argument&) {
  } catch (const phm::runtime_error&) {
  }
  return 0;
}

}  // namespace phm::fuzz

#endif  // PHM_FUZZ_COMMON_HPP
