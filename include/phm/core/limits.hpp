// Resource limits (docs/error_handling.md, "Limits"): a request whose working set cannot fit
// the machine is refused before anything is allocated, with the estimate in the message.
#ifndef PHM_CORE_LIMITS_HPP
#define PHM_CORE_LIMITS_HPP

#include <cstdint>
#include <string>
#include <string_view>

namespace phm {

/// Physical memory of this machine in bytes (sysconf); 0 when unknown. The environment variable
/// PHM_MEMORY_LIMIT (bytes) lowers it, so limits can be tested and tightened.
[[nodiscard]] std::uint64_t memory_limit() noexcept;

/// "15.2 GB", "812 MB": bytes for messages (decimal units).
[[nodiscard]] std::string format_bytes(double bytes);

/// Refuse a request that would need `bytes` (an estimate made before allocating): throws
/// phm::invalid_argument "<what> would need 15.2 GB but this machine has 8.00 GB; <hint>".
void check_memory(double bytes, std::string_view what, std::string_view hint);

}  // namespace phm

#endif  // PHM_CORE_LIMITS_HPP
