// Resource limits (include/phm/core/limits.hpp).
#include <phm/core/error.hpp>
#include <phm/core/limits.hpp>

#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace phm {

std::uint64_t memory_limit() noexcept {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  std::uint64_t limit = pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
  if (const char* env = std::getenv("PHM_MEMORY_LIMIT")) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(env, &end, 10);
    if (end != env && *end == '\0' && v > 0 && (limit == 0 || v < limit)) limit = v;
  }
  return limit;
}

std::string format_bytes(double bytes) {
  char buffer[64];
  const char* unit = "bytes";
  double v = bytes;
  for (const char* u : {"kB", "MB", "GB", "TB", "PB", "EB"}) {
    if (v < 1000.0) break;
    v /= 1000.0;
    unit = u;
  }
  if (v >= 1000.0) std::snprintf(buffer, sizeof buffer, "%.3g %s", v, unit);  // beyond EB
  else std::snprintf(buffer, sizeof buffer, v < 10 ? "%.2f %s" : v < 100 ? "%.1f %s" : "%.0f %s", v, unit);
  return buffer;
}

void check_memory(double bytes, std::string_view what, std::string_view hint) {
  const std::uint64_t limit = memory_limit();
  if (limit == 0 || bytes <= static_cast<double>(limit)) return;
  detail::raise<invalid_argument>(what, " would need ", format_bytes(bytes), " but this machine has ",
                                  format_bytes(static_cast<double>(limit)), "; ", hint);
}

}  // namespace phm
