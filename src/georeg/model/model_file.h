#pragma once
// Reading a model file into memory with a size limit (untrusted input).
#include <string>

namespace georeg::model {

/// The whole file as bytes. Throws InputError(path, "", ...) when it cannot
/// be opened or read, or is larger than max_mib (0 = no limit).
std::string read_model_file(const std::string& path, double max_mib);

/// File name suffix in lower case, with every dot: "a/b.City.JSON" -> ".city.json".
std::string lower_suffix(const std::string& path);

}  // namespace georeg::model
