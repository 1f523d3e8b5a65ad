#include "georeg/model/model_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "georeg/common/error.h"

namespace georeg::model {

std::string read_model_file(const std::string& path, double max_mib) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "is a directory: expected a model file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError(path, "", "cannot determine the size: expected a regular file");
  const double mib = static_cast<double>(size) / (1024.0 * 1024.0);
  if (max_mib > 0.0 && mib > max_mib)
    throw InputError(path, "", "file of " + std::to_string(mib) + " MiB exceeds the limit max_file_mib = " +
                                   std::to_string(max_mib) + " MiB");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.seekg(0, std::ios::beg);
  if (size > 0 && !in.read(text.data(), size))
    throw InputError(path, InputError::byte(static_cast<std::uint64_t>(in.gcount())), "read error");
  return text;
}

std::string lower_suffix(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  const std::size_t dot = name.find('.');
  if (dot == std::string::npos) return "";
  std::string s = name.substr(dot);
  for (char& c : s) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return s;
}

}  // namespace georeg::model
