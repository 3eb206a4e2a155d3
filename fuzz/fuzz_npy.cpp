// libFuzzer target: the .npy reader (phm::io::parse_npy) and the table a command builds from it.
#include "fuzz_common.hpp"

#include <phm/io/npy.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const phm::io::NpyArray array = phm::io::parse_npy(bytes, "fuzz.npy");
    const phm::io::Table table = phm::io::table_from_npy(array, "x", "fuzz.npy");
    if (!table.names().empty()) (void)phm::io::format_npy(table);
  } catch (const phm::invalid_argument&) {
  } catch (const phm::runtime_error&) {
  }
  return 0;
}
