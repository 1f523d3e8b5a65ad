#pragma once
// PNG encoding of report images with GDAL's PNG driver (no further library),
// and base64 for embedding them in the self-contained HTML.
#include <string>

#include "georeg/report/image.h"

namespace georeg::report {

/// The PNG file's bytes. std::runtime_error when GDAL has no PNG driver.
std::string encode_png(const Image& image);
/// Writes `image` as a PNG file; InputError naming the path when it cannot be written.
void write_png(const Image& image, const std::string& path);
/// RFC 4648 base64 (with padding).
std::string base64(const std::string& bytes);

}  // namespace georeg::report
