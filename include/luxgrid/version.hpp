#pragma once
/// \file version.hpp
/// The library's version; the CMake package version (luxgridConfigVersion.cmake) is the same.
namespace luxgrid {
inline constexpr int k_version_major = 0;
inline constexpr int k_version_minor = 1;
inline constexpr int k_version_patch = 0;
inline constexpr const char* k_version_string = "0.1.0";
}  // namespace luxgrid
