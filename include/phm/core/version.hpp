// phm — physics-aided prognostics and health management for servo-driven joints.
// Single source of truth for the version; CMake parses the three macros below.
#ifndef PHM_CORE_VERSION_HPP
#define PHM_CORE_VERSION_HPP

#define PHM_VERSION_MAJOR 0
#define PHM_VERSION_MINOR 1
#define PHM_VERSION_PATCH 0

namespace phm {

/// Library version as "MAJOR.MINOR.PATCH".
[[nodiscard]] constexpr const char* version_string() noexcept {
#define PHM_DETAIL_STR2(x) #x
#define PHM_DETAIL_STR(x) PHM_DETAIL_STR2(x)
  return PHM_DETAIL_STR(PHM_VERSION_MAJOR) "." PHM_DETAIL_STR(PHM_VERSION_MINOR) "." PHM_DETAIL_STR(
      PHM_VERSION_PATCH);
#undef PHM_DETAIL_STR
#undef PHM_DETAIL_STR2
}

}  // namespace phm

#endif  // PHM_CORE_VERSION_HPP
