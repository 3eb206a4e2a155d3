// Shared body of the libFuzzer targets (fuzz/README.md): the bytes go through the same entry
// point as a file given to the tool, and every refusal must be one of phm's exceptions. Anything
// else — a crash, a sanitizer report, a leak, another exception type — is a finding.
#ifndef PHM_FUZZ_COMMON_HPP
#define PHM_FUZZ_COMMON_HPP

#include <phm/core.hpp>
#include <phm/io.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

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
