// Choosing the reader for a file: by extension, else by content.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "luxgrid/photometry.hpp"
#include "photometry/text_scan.hpp"

namespace luxgrid {

namespace {
/// IES when the content has a TILT= line or starts like a version line; otherwise EULUMDAT.
bool looks_like_ies(std::string_view bytes) {
  for (const auto& line : detail::split_lines(bytes.substr(0, 1 << 16))) {
    const std::string_view t = detail::trim(line.text);
    if (detail::starts_with_nocase(t, "TILT") || detail::starts_with_nocase(t, "IESNA") ||
        detail::starts_with_nocase(t, "IES:")) {
      return true;
    }
  }
  return false;
}
}  // namespace

Photometry read_photometry_file(const std::string& path) {
  const std::filesystem::path fs_path(path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(fs_path, ec)) {
    throw InputError(path + ": no such photometric file");
  }
  const auto size = std::filesystem::file_size(fs_path, ec);
  if (ec || size > detail::kMaxPhotometryFileBytes) {
    throw InputError(path + ": file is larger than 64 MiB; not a photometric file");
  }
  std::ifstream in(fs_path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();

  std::string ext = fs_path.extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const std::string base_dir = fs_path.parent_path().string();
  if (ext == ".ies") return parse_ies(bytes, path, base_dir);
  if (ext == ".ldt") return parse_ldt(bytes, path);
  return looks_like_ies(bytes) ? parse_ies(bytes, path, base_dir) : parse_ldt(bytes, path);
}

}  // namespace luxgrid
