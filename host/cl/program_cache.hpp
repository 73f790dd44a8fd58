#pragma once
// On-disk cache of OpenCL program binaries.
//
// The key is the full text of everything that changes the binary: the kernel source, the build
// options, the device name, the driver version and the platform version (LuxCore's cache
// ignored the driver version and loaded stale binaries after upgrades). The file name is a
// 64-bit hash of that text, and the entry stores the whole key text too, so that a hash
// collision is detected, not trusted. Each entry carries a checksum of the binary; a truncated
// or corrupt entry is reported as a miss (and rebuilt by the caller).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace luxgrid::detail {

class ProgramCache {
 public:
  /// Disabled when LUXGRID_NO_CACHE=1; folder LUXGRID_CACHE_DIR, else $XDG_CACHE_HOME/luxgrid,
  /// else ~/.cache/luxgrid.
  static ProgramCache from_environment();
  ProgramCache(std::filesystem::path folder, bool enabled);

  bool enabled() const { return enabled_; }
  const std::filesystem::path& folder() const { return folder_; }

  enum class LoadStatus { hit, miss, corrupt };
  struct LoadResult {
    LoadStatus status = LoadStatus::miss;
    std::vector<unsigned char> binary;
  };
  LoadResult load(const std::string& key_text) const;
  /// Writes atomically (temporary file + rename). Failures are ignored: a cache that cannot be
  /// written only costs compile time.
  void store(const std::string& key_text, const std::vector<unsigned char>& binary) const;
  std::filesystem::path entry_path(const std::string& key_text) const;

 private:
  std::filesystem::path folder_;
  bool enabled_ = false;
};

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t seed = 14695981039346656037ull);

}  // namespace luxgrid::detail
