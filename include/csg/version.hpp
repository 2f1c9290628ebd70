#pragma once
/// @file version.hpp
/// The one place the libcsg version is defined. CMake parses these three lines.

#define CSG_VERSION_MAJOR 0
#define CSG_VERSION_MINOR 1
#define CSG_VERSION_PATCH 0

#define CSG_DETAIL_STR2(x) #x
#define CSG_DETAIL_STR(x) CSG_DETAIL_STR2(x)
/// "MAJOR.MINOR.PATCH" as a string literal.
#define CSG_VERSION_STRING \
  CSG_DETAIL_STR(CSG_VERSION_MAJOR) "." CSG_DETAIL_STR(CSG_VERSION_MINOR) "." CSG_DETAIL_STR(CSG_VERSION_PATCH)

namespace csg {
/// The library version as "MAJOR.MINOR.PATCH".
inline constexpr const char* version_string() noexcept { return CSG_VERSION_STRING; }
}  // namespace csg
