#include "georeg/report/png.h"

#include <cpl_vsi.h>
#include <gdal_priv.h>

#include <atomic>
#include <fstream>
#include <stdexcept>

#include "georeg/common/error.h"

namespace georeg::report {

std::string encode_png(const Image& image) {
  if (image.empty()) throw std::invalid_argument("encode_png: empty image");
  GDALAllRegister();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* png = GetGDALDriverManager()->GetDriverByName("PNG");
  if (!mem || !png) throw std::runtime_error("encode_png: GDAL has no MEM or PNG driver");
  GDALDataset* src = mem->Create("", image.width(), image.height(), 3, GDT_Byte, nullptr);
  if (!src) throw std::runtime_error("encode_png: cannot create a GDAL MEM dataset");
  // Interleaved RGB rows: band b starts at byte b, pixels 3 bytes apart.
  auto* data = const_cast<std::uint8_t*>(image.rgb().data());
  int bands[3] = {1, 2, 3};
  const CPLErr e = src->RasterIO(GF_Write, 0, 0, image.width(), image.height(), data, image.width(), image.height(),
                                 GDT_Byte, 3, bands, 3, static_cast<GSpacing>(image.width()) * 3, 1, nullptr);
  if (e != CE_None) {
    GDALClose(src);
    throw std::runtime_error("encode_png: writing the pixels failed");
  }
  static std::atomic<unsigned> counter{0};
  const std::string vsi = "/vsimem/georeg_report_" + std::to_string(counter++) + ".png";
  GDALDataset* out = png->CreateCopy(vsi.c_str(), src, FALSE, nullptr, nullptr, nullptr);
  GDALClose(src);
  if (!out) throw std::runtime_error("encode_png: the PNG driver failed");
  GDALClose(out);
  vsi_l_offset n = 0;
  GByte* buf = VSIGetMemFileBuffer(vsi.c_str(), &n, FALSE);
  std::string bytes(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(n));
  VSIUnlink(vsi.c_str());
  return bytes;
}

void write_png(const Image& image, const std::string& path) {
  const std::string bytes = encode_png(image);
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw InputError(path, "", "cannot write the PNG file");
}

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace georeg::report
