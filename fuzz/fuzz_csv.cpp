// libFuzzer target: the CSV reader (phm::io::parse_csv) and the accessors a command uses next.
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const phm::io::Table table = phm::io::parse_csv(text, "fuzz.csv");
    for (const auto& name : table.names()) {
      const auto cells = table.text(name);
      if (cells.size() != table.rows()) __builtin_trap();
    }
    const auto numeric = table.numeric_names();
    if (!numeric.empty()) (void)table.matrix(numeric);
    (void)phm::io::format_csv(table);
  } catch (const phm::invalid_argument&) {
  } catch (const phm::runtime_error&) {
  }
  return 0;
}
