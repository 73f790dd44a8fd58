#include "host/cl/program_cache.hpp"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <system_error>

namespace luxgrid::detail {
namespace {

constexpr char k_magic[8] = {'L', 'G', 'K', 'C', 'A', 'C', 'H', '1'};

std::string hex64(std::uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = digits[v & 15u];
  return s;
}

void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

bool get_u64(const std::string& in, std::size_t& pos, std::uint64_t& v) {
  if (in.size() < pos + 8) return false;
  v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[pos + static_cast<std::size_t>(i)])) << (8 * i);
  pos += 8;
  return true;
}

}  // namespace

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t seed) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint64_t h = seed;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

ProgramCache ProgramCache::from_environment() {
  const char* off = std::getenv("LUXGRID_NO_CACHE");
  const bool enabled = !(off && *off && std::string(off) != "0");
  std::filesystem::path folder;
  if (const char* dir = std::getenv("LUXGRID_CACHE_DIR"); dir && *dir) {
    folder = dir;
  } else if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    folder = std::filesystem::path(xdg) / "luxgrid";
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    folder = std::filesystem::path(home) / ".cache" / "luxgrid";
  } else {
    return ProgramCache({}, false);
  }
  return ProgramCache(folder, enabled);
}

ProgramCache::ProgramCache(std::filesystem::path folder, bool enabled)
    : folder_(std::move(folder)), enabled_(enabled && !folder_.empty()) {}

std::filesystem::path ProgramCache::entry_path(const std::string& key_text) const {
  return folder_ / (hex64(fnv1a64(key_text.data(), key_text.size())) + ".clbin");
}

ProgramCache::LoadResult ProgramCache::load(const std::string& key_text) const {
  LoadResult result;
  if (!enabled_) return result;
  std::ifstream in(entry_path(key_text), std::ios::binary);
  if (!in) return result;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  result.status = LoadStatus::corrupt;
  if (bytes.size() < sizeof(k_magic) || std::memcmp(bytes.data(), k_magic, sizeof(k_magic)) != 0) return result;
  std::size_t pos = sizeof(k_magic);
  std::uint64_t key_size = 0, bin_size = 0, checksum = 0;
  if (!get_u64(bytes, pos, key_size) || key_size > bytes.size() - pos) return result;
  if (bytes.compare(pos, static_cast<std::size_t>(key_size), key_text) != 0 || key_size != key_text.size()) {
    result.status = LoadStatus::miss;  // a hash collision: another key owns this file
    return result;
  }
  pos += static_cast<std::size_t>(key_size);
  if (!get_u64(bytes, pos, bin_size) || bin_size == 0 || bin_size > bytes.size() - pos) return result;
  const std::size_t bin_pos = pos;
  pos += static_cast<std::size_t>(bin_size);
  if (!get_u64(bytes, pos, checksum) || pos != bytes.size()) return result;
  if (fnv1a64(bytes.data() + bin_pos, static_cast<std::size_t>(bin_size)) != checksum) return result;
  result.binary.assign(bytes.begin() + static_cast<std::ptrdiff_t>(bin_pos),
                       bytes.begin() + static_cast<std::ptrdiff_t>(bin_pos + bin_size));
  result.status = LoadStatus::hit;
  return result;
}

void ProgramCache::store(const std::string& key_text, const std::vector<unsigned char>& binary) const {
  if (!enabled_ || binary.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec) return;
  std::string bytes(k_magic, sizeof(k_magic));
  put_u64(bytes, key_text.size());
  bytes += key_text;
  put_u64(bytes, binary.size());
  bytes.append(reinterpret_cast<const char*>(binary.data()), binary.size());
  put_u64(bytes, fnv1a64(binary.data(), binary.size()));
  const auto final_path = entry_path(key_text);
  auto tmp = final_path;
  tmp += ".tmp" + std::to_string(std::random_device{}());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return;
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      return;
    }
  }
  std::filesystem::rename(tmp, final_path, ec);
  if (ec) std::filesystem::remove(tmp, ec);
}

}  // namespace luxgrid::detail
