#include "graspq/input_file.h"

#include <cerrno>
#include <cstring>

#include "graspq/types.h"

namespace graspq {

std::ifstream openInputFile(const std::filesystem::path& path, std::string_view kind) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError(path.string() + ": is a directory, not a " + std::string(kind));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open " + std::string(kind) + " (" + std::strerror(errno) + ")");
  return in;
}

std::string quoteForMessage(std::string_view text) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string result(1, '\'');  // (not "'" + string: GCC 12 warns -Wrestrict on it)
  for (std::size_t i = 0; i < text.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      result += static_cast<char>(c);
    } else {
      result += "\\x";
      result += hex[c >> 4];
      result += hex[c & 15];
    }
  }
  if (text.size() > 40) result += "...";
  result += '\'';
  return result;
}

}  // namespace graspq
