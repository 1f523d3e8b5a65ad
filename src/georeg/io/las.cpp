#include "georeg/io/las.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/io/pointfile_binary.h"

namespace georeg::io {

namespace {

using detail::ByteReader;
using detail::load_le;
using detail::store_le;

// Public header block layout (LAS 1.4 R15, Table 3); offsets in bytes.
constexpr std::size_t kHeaderSize12 = 227, kHeaderSize13 = 235, kHeaderSize14 = 375;
constexpr std::size_t kOffGlobalEncoding = 6, kOffGuid = 8, kOffVersion = 24, kOffSystem = 26, kOffSoftware = 58,
                      kOffDay = 90, kOffYear = 92, kOffHeaderSize = 94, kOffPointData = 96, kOffNumVlrs = 100,
                      kOffFormat = 104, kOffRecordLength = 105, kOffLegacyCount = 107, kOffLegacyByReturn = 111,
                      kOffScale = 131, kOffOffset = 155, kOffMaxX = 179, kOffWaveform = 227, kOffEvlrStart = 235,
                      kOffNumEvlrs = 243, kOffCount = 247, kOffByReturn = 255;
constexpr std::size_t kVlrHeader = 54, kEvlrHeader = 60;
constexpr std::uint16_t kWktRecord = 2112, kGeoKeyRecord = 34735;
constexpr std::uint16_t kGeoKeyModelType = 1024, kGeoKeyRasterType = 1025, kGeoKeyGeographicType = 2048,
                        kGeoKeyProjectedType = 3072;
constexpr double kScanAngleStep14 = 0.006;  // degrees per unit, formats 6–10
constexpr std::size_t kChunkPoints = 1 << 16;   // points per chunk of read_las / write_las
constexpr std::size_t kChunkBytes = 1 << 21;    // bytes per read of point records
/// Points reserved up front by read_las; beyond, the arrays grow as read
/// (the count of a non-seekable stream is not vouched for by a file size).
constexpr std::size_t kMaxReserve = std::size_t{1} << 24;

std::string fixed_string(const unsigned char* p, std::size_t n) {
  std::size_t len = 0;
  while (len < n && p[len] != 0) ++len;
  return std::string(reinterpret_cast<const char*>(p), len);
}

void put_fixed_string(unsigned char* p, std::size_t n, const std::string& s) {
  std::memset(p, 0, n);
  std::memcpy(p, s.data(), std::min(n, s.size()));
}

bool format_has_gps(int f) { return f == 1 || f == 3 || f >= 6; }
bool format_has_rgb(int f) { return f == 2 || f == 3 || f == 7 || f == 8; }
bool format_has_nir(int f) { return f == 8; }

/// EPSG code from a GeoKeyDirectory (u16 array: version, revision, minor, count, then keys of 4).
int epsg_from_geokeys(const std::vector<unsigned char>& d) {
  if (d.size() < 8) return 0;
  const std::size_t n = load_le<std::uint16_t>(d.data() + 6);
  int geographic = 0;
  for (std::size_t k = 0; k < n && 8 + 8 * (k + 1) <= d.size(); ++k) {
    const unsigned char* e = d.data() + 8 + 8 * k;
    const auto id = load_le<std::uint16_t>(e), location = load_le<std::uint16_t>(e + 2),
               value = load_le<std::uint16_t>(e + 6);
    if (location != 0 || value == 0 || value == 32767) continue;  // 32767: user-defined
    if (id == kGeoKeyProjectedType) return value;
    if (id == kGeoKeyGeographicType) geographic = value;
  }
  return geographic;
}

}  // namespace

bool LasHeader::has_gps_time() const { return format_has_gps(point_format); }
bool LasHeader::has_rgb() const { return format_has_rgb(point_format); }
bool LasHeader::has_nir() const { return format_has_nir(point_format); }

std::size_t las_point_size(int f) {
  switch (f) {
    case 0: return 20;
    case 1: return 28;
    case 2: return 26;
    case 3: return 34;
    case 6: return 30;
    case 7: return 36;
    case 8: return 38;
    default: return 0;
  }
}

void LasPoints::clear() { *this = LasPoints{}; }

void LasPoints::reserve(std::size_t n) {
  xyz.reserve(n);
  intensity.reserve(n);
  return_number.reserve(n);
  number_of_returns.reserve(n);
  classification.reserve(n);
  flags.reserve(n);
  scan_angle_deg.reserve(n);
  user_data.reserve(n);
  point_source_id.reserve(n);
}

void LasPoints::check_consistent() const {
  const std::size_t n = xyz.size();
  auto check = [n](std::size_t m, const char* name) {
    if (m != 0 && m != n) {
      throw std::invalid_argument(std::string("LAS points: '") + name + "' has " + std::to_string(m) +
                                  " entries, expected 0 or " + std::to_string(n));
    }
  };
  check(intensity.size(), "intensity");
  check(return_number.size(), "return_number");
  check(number_of_returns.size(), "number_of_returns");
  check(classification.size(), "classification");
  check(flags.size(), "flags");
  check(scan_angle_deg.size(), "scan_angle_deg");
  check(user_data.size(), "user_data");
  check(point_source_id.size(), "point_source_id");
  check(gps_time.size(), "gps_time");
  check(rgb.size(), "rgb");
  check(nir.size(), "nir");
}

// ---------------------------------------------------------------- reading
struct LasReader::Impl {
  Impl(std::istream& in, const std::string& name) : r(in, name) {}
  ByteReader r;
};

LasReader::LasReader(const std::string& path) {
  auto f = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*f) throw InputError(path, "", "cannot open the file for reading");
  file_ = std::move(f);
  impl_ = std::make_unique<Impl>(*file_, path);
  open();
}

LasReader::LasReader(std::istream& in, const std::string& name) : impl_(std::make_unique<Impl>(in, name)) { open(); }

LasReader::~LasReader() = default;

void LasReader::open() {
  ByteReader& r = impl_->r;
  auto fail = [&](std::uint64_t at, const std::string& m) { r.fail(at, m); };
  LasHeader& h = header_;

  const unsigned char* sig = r.take(4, "file signature");
  if (std::memcmp(sig, "LASF", 4) != 0) fail(0, "bad signature: expected 'LASF' (not a LAS file)");
  std::vector<unsigned char> b(kHeaderSize12);
  std::memcpy(b.data(), sig, 4);
  r.read(b.data() + 4, kHeaderSize12 - 4, "LAS public header block (227 bytes)");

  h.file_source_id = load_le<std::uint16_t>(&b[4]);
  h.global_encoding = load_le<std::uint16_t>(&b[kOffGlobalEncoding]);
  std::memcpy(h.guid.data(), &b[kOffGuid], 16);
  h.version_major = b[kOffVersion];
  h.version_minor = b[kOffVersion + 1];
  if (h.version_major != 1 || h.version_minor > 4) {
    fail(kOffVersion, "unsupported LAS version " + std::to_string(h.version_major) + "." +
                          std::to_string(h.version_minor) + ", expected 1.0 to 1.4");
  }
  h.system_identifier = fixed_string(&b[kOffSystem], 32);
  h.generating_software = fixed_string(&b[kOffSoftware], 32);
  h.creation_day = load_le<std::uint16_t>(&b[kOffDay]);
  h.creation_year = load_le<std::uint16_t>(&b[kOffYear]);
  h.header_size = load_le<std::uint16_t>(&b[kOffHeaderSize]);
  const std::size_t min_header =
      h.version_minor >= 4 ? kHeaderSize14 : h.version_minor == 3 ? kHeaderSize13 : kHeaderSize12;
  if (h.header_size < min_header) {
    fail(kOffHeaderSize, "header size " + std::to_string(h.header_size) + " is smaller than the " +
                             std::to_string(min_header) + " bytes of a LAS 1." + std::to_string(h.version_minor) +
                             " header");
  }
  b.resize(h.header_size);
  r.read(b.data() + kHeaderSize12, h.header_size - kHeaderSize12, "rest of the public header block");

  h.offset_to_point_data = load_le<std::uint32_t>(&b[kOffPointData]);
  h.number_of_vlrs = load_le<std::uint32_t>(&b[kOffNumVlrs]);
  const std::uint8_t format_byte = b[kOffFormat];
  if (format_byte & 0xC0) {
    fail(kOffFormat, "point data format " + std::to_string(format_byte) +
                         " has the LAZ compression bits set: compressed LAZ is not supported (decompress first)");
  }
  h.point_format = format_byte;
  if (las_point_size(h.point_format) == 0) {
    fail(kOffFormat, "point data format " + std::to_string(h.point_format) +
                         " is not supported, expected 0, 1, 2, 3, 6, 7 or 8 (4, 5, 9, 10 carry waveforms)");
  }
  if (h.point_format >= 6 && h.version_minor < 4) {
    fail(kOffFormat, "point data format " + std::to_string(h.point_format) + " needs LAS 1.4, the file is 1." +
                         std::to_string(h.version_minor));
  }
  h.point_record_length = load_le<std::uint16_t>(&b[kOffRecordLength]);
  if (h.point_record_length < las_point_size(h.point_format)) {
    fail(kOffRecordLength, "point record length " + std::to_string(h.point_record_length) +
                               " is smaller than the " + std::to_string(las_point_size(h.point_format)) +
                               " bytes of point format " + std::to_string(h.point_format));
  }
  const std::uint32_t legacy = load_le<std::uint32_t>(&b[kOffLegacyCount]);
  h.point_count = legacy;
  for (int k = 0; k < 5; ++k) h.points_by_return[k] = load_le<std::uint32_t>(&b[kOffLegacyByReturn + 4 * k]);
  const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    h.scale[k] = load_le<double>(&b[kOffScale + 8 * k]);
    h.offset[k] = load_le<double>(&b[kOffOffset + 8 * k]);
    h.max[k] = load_le<double>(&b[kOffMaxX + 16 * k]);
    h.min[k] = load_le<double>(&b[kOffMaxX + 16 * k + 8]);
    if (!std::isfinite(h.offset[k])) {
      fail(kOffOffset + 8 * k, std::string(axis[k]) + " offset is not finite");
    }
    // Every 32-bit integer times the scale, plus the offset, must stay finite.
    if (!std::isfinite(h.scale[k]) || h.scale[k] == 0.0 ||
        !std::isfinite(std::ldexp(std::abs(h.scale[k]), 31) + std::abs(h.offset[k]))) {
      fail(kOffScale + 8 * k, std::string(axis[k]) + " scale factor " + std::to_string(h.scale[k]) +
                                  " is not a usable non-zero finite number");
    }
    if (!std::isfinite(h.max[k])) fail(kOffMaxX + 16 * k, std::string("max ") + axis[k] + " is not finite");
    if (!std::isfinite(h.min[k])) fail(kOffMaxX + 16 * k + 8, std::string("min ") + axis[k] + " is not finite");
  }
  if (h.version_minor >= 3) h.waveform_start = load_le<std::uint64_t>(&b[kOffWaveform]);
  if (h.version_minor >= 4) {
    h.evlr_start = load_le<std::uint64_t>(&b[kOffEvlrStart]);
    h.number_of_evlrs = load_le<std::uint32_t>(&b[kOffNumEvlrs]);
    const std::uint64_t count = load_le<std::uint64_t>(&b[kOffCount]);
    if (legacy != 0 && count != legacy) {
      fail(kOffLegacyCount, "legacy point count " + std::to_string(legacy) + " disagrees with the LAS 1.4 count " +
                                std::to_string(count) + " at byte " + std::to_string(kOffCount));
    }
    if (count != 0) {
      h.point_count = count;
      for (int k = 0; k < 15; ++k) h.points_by_return[k] = load_le<std::uint64_t>(&b[kOffByReturn + 8 * k]);
    }
  }
  if (h.point_count > 0) {
    for (int k = 0; k < 3; ++k) {
      if (h.min[k] > h.max[k]) {
        fail(kOffMaxX + 16 * k + 8, std::string("min ") + axis[k] + " " + std::to_string(h.min[k]) +
                                        " is above max " + std::to_string(h.max[k]));
      }
    }
  }

  // Point data position and extent against the file size.
  if (h.offset_to_point_data < h.header_size) {
    fail(kOffPointData, "offset to point data " + std::to_string(h.offset_to_point_data) +
                            " lies inside the header (" + std::to_string(h.header_size) + " bytes)");
  }
  const auto size = r.size();
  if (size && h.offset_to_point_data > *size) {
    fail(kOffPointData, "offset to point data " + std::to_string(h.offset_to_point_data) +
                            " is beyond the end of the file (" + std::to_string(*size) + " bytes)");
  }
  const std::uint64_t rec = h.point_record_length;
  if (h.point_count > (std::numeric_limits<std::uint64_t>::max() - h.offset_to_point_data) / rec) {
    fail(kOffLegacyCount, "point count × record length overflows");
  }
  const std::uint64_t points_end = h.offset_to_point_data + h.point_count * rec;
  if (size && points_end > *size) {
    fail(kOffPointData, std::to_string(h.point_count) + " points of " + std::to_string(rec) + " bytes from byte " +
                            std::to_string(h.offset_to_point_data) + " need " + std::to_string(points_end) +
                            " bytes, the file has " + std::to_string(*size) + ": truncated or wrong point count");
  }

  // VLRs between the header and the point data.
  auto read_record = [&](bool extended, std::uint64_t limit, const std::string& what) {
    const std::uint64_t at = r.offset();
    const std::size_t hs = extended ? kEvlrHeader : kVlrHeader;
    if (at + hs > limit) fail(at, what + " header (" + std::to_string(hs) + " bytes) overruns " +
                                      (extended ? "the end of the file" : "the point data offset"));
    const unsigned char* v = r.take(hs, what + " header");
    LasVlr vlr;
    vlr.extended = extended;
    vlr.user_id = fixed_string(v + 2, 16);
    vlr.record_id = load_le<std::uint16_t>(v + 18);
    const std::uint64_t len = extended ? load_le<std::uint64_t>(v + 20) : load_le<std::uint16_t>(v + 20);
    vlr.description = fixed_string(v + (extended ? 28 : 22), 32);
    if (len > limit - (at + hs)) {
      fail(at + 20, what + " ('" + vlr.user_id + "' " + std::to_string(vlr.record_id) + ") declares " +
                        std::to_string(len) + " bytes of data, which overruns " +
                        (extended ? "the end of the file" : "the point data offset ") +
                        (extended ? std::string() : std::to_string(limit)));
    }
    vlr.data.resize(static_cast<std::size_t>(len));
    r.read(vlr.data.data(), vlr.data.size(), what + " data");
    h.vlrs.push_back(std::move(vlr));
  };
  r.seek(h.header_size, "the first VLR");
  for (std::uint32_t k = 0; k < h.number_of_vlrs; ++k) {
    read_record(false, h.offset_to_point_data, "VLR " + std::to_string(k));
  }
  if (h.number_of_evlrs > 0) {
    if (!size) {
      spdlog::warn("{}: {} EVLRs not read (stream cannot seek)", r.source(), h.number_of_evlrs);
    } else {
      if (h.evlr_start < points_end || h.evlr_start > *size) {
        fail(kOffEvlrStart, "start of the first EVLR " + std::to_string(h.evlr_start) +
                                " is not between the end of the points (" + std::to_string(points_end) +
                                ") and the end of the file (" + std::to_string(*size) + ")");
      }
      r.seek(h.evlr_start, "the first EVLR");
      for (std::uint32_t k = 0; k < h.number_of_evlrs; ++k) read_record(true, *size, "EVLR " + std::to_string(k));
    }
  }
  for (const auto& v : h.vlrs) {
    if (v.user_id != "LASF_Projection") continue;
    if (v.record_id == kWktRecord) {
      h.wkt = fixed_string(v.data.data(), v.data.size());
    } else if (v.record_id == kGeoKeyRecord) {
      h.epsg = epsg_from_geokeys(v.data);
    }
  }
  r.seek(h.offset_to_point_data, "the point data");
}

std::size_t LasReader::read(LasPoints& out, std::size_t max_points) {
  out.clear();
  const LasHeader& h = header_;
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(max_points, points_left()));
  if (n == 0) return 0;
  const int f = h.point_format;
  const bool legacy = f < 6;
  out.reserve(n);
  if (format_has_gps(f)) out.gps_time.reserve(n);
  if (format_has_rgb(f)) out.rgb.reserve(n);
  if (format_has_nir(f)) out.nir.reserve(n);
  const std::size_t rec = h.point_record_length;
  const std::size_t gps_at = legacy ? 20 : 22;
  const std::size_t rgb_at = f == 2 ? 20 : f == 3 ? 28 : 30;
  ByteReader& r = impl_->r;
  for (std::size_t done = 0; done < n;) {
    const std::size_t k = std::min(n - done, std::max<std::size_t>(1, kChunkBytes / rec));
    const unsigned char* p = r.take(k * rec, "point records " + std::to_string(done_ + done) + ".." +
                                                 std::to_string(done_ + done + k - 1));
    for (std::size_t i = 0; i < k; ++i, p += rec) {
      const Eigen::Vector3d q(load_le<std::int32_t>(p), load_le<std::int32_t>(p + 4), load_le<std::int32_t>(p + 8));
      out.xyz.emplace_back(q.cwiseProduct(h.scale) + h.offset);
      out.intensity.push_back(load_le<std::uint16_t>(p + 12));
      const std::uint8_t b14 = p[14], b15 = p[15];
      if (legacy) {
        out.return_number.push_back(b14 & 0x07);
        out.number_of_returns.push_back((b14 >> 3) & 0x07);
        out.classification.push_back(b15 & 0x1F);
        // synthetic/key-point/withheld (class bits 5–7) → flag bits 0–2; scan direction, edge → 4, 5.
        out.flags.push_back(static_cast<std::uint8_t>(((b15 >> 5) & 0x07) | (((b14 >> 6) & 0x03) << 4)));
        out.scan_angle_deg.push_back(static_cast<float>(static_cast<std::int8_t>(p[16])));
        out.user_data.push_back(p[17]);
        out.point_source_id.push_back(load_le<std::uint16_t>(p + 18));
      } else {
        out.return_number.push_back(b14 & 0x0F);
        out.number_of_returns.push_back(b14 >> 4);
        // class flags → 0–3, scan direction, edge → 4, 5, scanner channel → 6, 7.
        out.flags.push_back(
            static_cast<std::uint8_t>((b15 & 0x0F) | (((b15 >> 6) & 0x03) << 4) | (((b15 >> 4) & 0x03) << 6)));
        out.classification.push_back(p[16]);
        out.user_data.push_back(p[17]);
        out.scan_angle_deg.push_back(
            static_cast<float>(load_le<std::int16_t>(p + 18) * kScanAngleStep14));
        out.point_source_id.push_back(load_le<std::uint16_t>(p + 20));
      }
      if (format_has_gps(f)) out.gps_time.push_back(load_le<double>(p + gps_at));
      if (format_has_rgb(f)) {
        out.rgb.push_back({load_le<std::uint16_t>(p + rgb_at), load_le<std::uint16_t>(p + rgb_at + 2),
                           load_le<std::uint16_t>(p + rgb_at + 4)});
      }
      if (format_has_nir(f)) out.nir.push_back(load_le<std::uint16_t>(p + 36));
    }
    done += k;
  }
  done_ += n;
  return n;
}

LasFile read_las(std::istream& in, const std::string& name) {
  LasReader reader(in, name);
  LasFile f;
  f.header = reader.header();
  LasPoints chunk;
  // Reserve only what the (size-checked) header promises.
  f.points.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(reader.points_left(), kMaxReserve)));
  while (reader.read(chunk, kChunkPoints) > 0) {
    auto append = [](auto& dst, const auto& src) { dst.insert(dst.end(), src.begin(), src.end()); };
    append(f.points.xyz, chunk.xyz);
    append(f.points.intensity, chunk.intensity);
    append(f.points.return_number, chunk.return_number);
    append(f.points.number_of_returns, chunk.number_of_returns);
    append(f.points.classification, chunk.classification);
    append(f.points.flags, chunk.flags);
    append(f.points.scan_angle_deg, chunk.scan_angle_deg);
    append(f.points.user_data, chunk.user_data);
    append(f.points.point_source_id, chunk.point_source_id);
    append(f.points.gps_time, chunk.gps_time);
    append(f.points.rgb, chunk.rgb);
    append(f.points.nir, chunk.nir);
  }
  return f;
}

LasFile read_las(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  return read_las(in, path);
}

// ---------------------------------------------------------------- writing
namespace {

int choose_format(const LasPoints& p, const LasWriteOptions& o) {
  if (o.point_format >= 0) return o.point_format;
  if (o.version_minor >= 4) {
    if (!p.nir.empty()) return 8;
    return p.rgb.empty() ? 6 : 7;
  }
  const bool gps = !p.gps_time.empty(), rgb = !p.rgb.empty();
  return gps ? (rgb ? 3 : 1) : (rgb ? 2 : 0);
}

std::vector<unsigned char> vlr_bytes(const std::string& user, std::uint16_t id, const std::string& description,
                                     const std::vector<unsigned char>& data) {
  std::vector<unsigned char> v(kVlrHeader + data.size(), 0);
  put_fixed_string(&v[2], 16, user);
  store_le<std::uint16_t>(&v[18], id);
  store_le<std::uint16_t>(&v[20], static_cast<std::uint16_t>(data.size()));
  put_fixed_string(&v[22], 32, description);
  std::copy(data.begin(), data.end(), v.begin() + kVlrHeader);
  return v;
}

}  // namespace

void write_las(std::ostream& out, const LasPoints& p, const LasWriteOptions& o) {
  p.check_consistent();
  const std::size_t n = p.size();
  if (o.version_minor < 2 || o.version_minor > 4) {
    throw std::invalid_argument("write_las: version 1." + std::to_string(o.version_minor) + " not written (1.2–1.4)");
  }
  const int f = choose_format(p, o);
  if (las_point_size(f) == 0) throw std::invalid_argument("write_las: point format " + std::to_string(f) + " not supported");
  if (f >= 6 && o.version_minor < 4) throw std::invalid_argument("write_las: point formats 6–8 need LAS 1.4");
  if (!p.gps_time.empty() && !format_has_gps(f)) {
    throw std::invalid_argument("write_las: point format " + std::to_string(f) + " has no GPS time");
  }
  if (!p.rgb.empty() && !format_has_rgb(f)) {
    throw std::invalid_argument("write_las: point format " + std::to_string(f) + " has no RGB");
  }
  if (!p.nir.empty() && !format_has_nir(f)) {
    throw std::invalid_argument("write_las: point format " + std::to_string(f) + " has no NIR");
  }
  if (!o.wkt.empty() && o.version_minor < 4) throw std::invalid_argument("write_las: a WKT CRS needs LAS 1.4");
  if (o.wkt.size() + 1 > 65535) throw std::invalid_argument("write_las: WKT longer than a VLR can hold");
  if (!(o.scale.array() > 0).all() || !o.scale.allFinite()) {
    throw std::invalid_argument("write_las: scale must be positive and finite");
  }
  if (o.epsg < 0 || o.epsg > 65535) throw std::invalid_argument("write_las: EPSG code out of the GeoKey range");

  // Offset: the minimum rounded down to a whole metre (or as given).
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  if (n) {
    lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < n; ++i) {
      if (!p.xyz[i].allFinite()) throw std::invalid_argument("write_las: point " + std::to_string(i) + " is not finite");
      lo = lo.cwiseMin(p.xyz[i]);
    }
  }
  Eigen::Vector3d offset = o.offset;
  for (int k = 0; k < 3; ++k) {
    if (std::isnan(offset[k])) offset[k] = std::floor(lo[k]);
    if (!std::isfinite(offset[k])) throw std::invalid_argument("write_las: offset must be finite");
  }

  const bool legacy = f < 6;
  const int max_return = legacy ? 7 : 15;
  std::array<std::uint64_t, 15> by_return{};
  Eigen::Vector3d qmin = Eigen::Vector3d::Zero(), qmax = Eigen::Vector3d::Zero();
  // Quantize first (validates every point before anything is written).
  std::vector<std::array<std::int32_t, 3>> q(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double v = std::round((p.xyz[i][k] - offset[k]) / o.scale[k]);
      if (!(v >= std::numeric_limits<std::int32_t>::min() && v <= std::numeric_limits<std::int32_t>::max())) {
        throw std::invalid_argument("write_las: point " + std::to_string(i) +
                                    " does not fit 32-bit integers with this scale and offset");
      }
      q[i][k] = static_cast<std::int32_t>(v);
    }
    const Eigen::Vector3d w(q[i][0] * o.scale[0] + offset[0], q[i][1] * o.scale[1] + offset[1],
                            q[i][2] * o.scale[2] + offset[2]);
    qmin = i ? qmin.cwiseMin(w) : w;
    qmax = i ? qmax.cwiseMax(w) : w;
    const int rn = p.return_number.empty() ? 1 : p.return_number[i];
    const int nr = p.number_of_returns.empty() ? 1 : p.number_of_returns[i];
    if (rn > max_return || nr > max_return) {
      throw std::invalid_argument("write_las: point " + std::to_string(i) + " return number/count above " +
                                  std::to_string(max_return) + " for format " + std::to_string(f));
    }
    if (legacy && !p.classification.empty() && p.classification[i] > 31) {
      throw std::invalid_argument("write_las: point " + std::to_string(i) + " class " +
                                  std::to_string(p.classification[i]) + " needs 8 bits (formats 6–8)");
    }
    if (rn >= 1) ++by_return[rn - 1];
  }

  // VLRs.
  std::vector<std::vector<unsigned char>> vlrs;
  if (!o.wkt.empty()) {
    std::vector<unsigned char> d(o.wkt.begin(), o.wkt.end());
    d.push_back(0);
    vlrs.push_back(vlr_bytes("LASF_Projection", kWktRecord, "OGC WKT coordinate system", d));
  }
  if (o.epsg > 0) {
    const std::uint16_t keys[] = {1, 1, 0, 3,  // directory version, revision, minor, number of keys
                                  kGeoKeyModelType, 0, 1, 1,  // projected
                                  kGeoKeyRasterType, 0, 1, 1,  // pixel is area
                                  kGeoKeyProjectedType, 0, 1, static_cast<std::uint16_t>(o.epsg)};
    std::vector<unsigned char> d(sizeof(keys));
    for (std::size_t k = 0; k < std::size(keys); ++k) store_le<std::uint16_t>(&d[2 * k], keys[k]);
    vlrs.push_back(vlr_bytes("LASF_Projection", kGeoKeyRecord, "GeoTIFF GeoKeyDirectoryTag", d));
  }

  const std::size_t hs = o.version_minor == 4 ? kHeaderSize14 : o.version_minor == 3 ? kHeaderSize13 : kHeaderSize12;
  std::size_t data_offset = hs;
  for (const auto& v : vlrs) data_offset += v.size();
  if (o.version_minor < 4 && n > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("write_las: more than 2^32 - 1 points need LAS 1.4");
  }

  std::vector<unsigned char> h(hs, 0);
  std::memcpy(&h[0], "LASF", 4);
  store_le<std::uint16_t>(&h[4], o.file_source_id);
  std::uint16_t ge = o.adjusted_gps_time ? 1 : 0;
  if (!o.wkt.empty()) ge |= 1 << 4;
  store_le<std::uint16_t>(&h[kOffGlobalEncoding], ge);
  h[kOffVersion] = 1;
  h[kOffVersion + 1] = static_cast<unsigned char>(o.version_minor);
  put_fixed_string(&h[kOffSystem], 32, o.system_identifier);
  put_fixed_string(&h[kOffSoftware], 32, o.generating_software);
  store_le<std::uint16_t>(&h[kOffDay], o.creation_day);
  store_le<std::uint16_t>(&h[kOffYear], o.creation_year);
  store_le<std::uint16_t>(&h[kOffHeaderSize], static_cast<std::uint16_t>(hs));
  store_le<std::uint32_t>(&h[kOffPointData], static_cast<std::uint32_t>(data_offset));
  store_le<std::uint32_t>(&h[kOffNumVlrs], static_cast<std::uint32_t>(vlrs.size()));
  h[kOffFormat] = static_cast<unsigned char>(f);
  const std::size_t rec = las_point_size(f);
  store_le<std::uint16_t>(&h[kOffRecordLength], static_cast<std::uint16_t>(rec));
  // Legacy counts: zero for formats 6–8 (LAS 1.4) and when they do not fit.
  if (legacy && n <= std::numeric_limits<std::uint32_t>::max()) {
    store_le<std::uint32_t>(&h[kOffLegacyCount], static_cast<std::uint32_t>(n));
    for (int k = 0; k < 5; ++k) store_le<std::uint32_t>(&h[kOffLegacyByReturn + 4 * k], static_cast<std::uint32_t>(by_return[k]));
  }
  for (int k = 0; k < 3; ++k) {
    store_le<double>(&h[kOffScale + 8 * k], o.scale[k]);
    store_le<double>(&h[kOffOffset + 8 * k], offset[k]);
    store_le<double>(&h[kOffMaxX + 16 * k], qmax[k]);
    store_le<double>(&h[kOffMaxX + 16 * k + 8], qmin[k]);
  }
  if (o.version_minor == 4) {
    store_le<std::uint64_t>(&h[kOffCount], n);
    for (int k = 0; k < 15; ++k) store_le<std::uint64_t>(&h[kOffByReturn + 8 * k], by_return[k]);
  }
  out.write(reinterpret_cast<const char*>(h.data()), static_cast<std::streamsize>(h.size()));
  for (const auto& v : vlrs) out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size()));

  const std::size_t gps_at = legacy ? 20 : 22;
  const std::size_t rgb_at = f == 2 ? 20 : f == 3 ? 28 : 30;
  std::vector<unsigned char> buf;
  buf.reserve(std::min(n, kChunkPoints) * rec);  // rec ≤ 38 bytes here
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t at = buf.size();
    buf.resize(at + rec, 0);
    unsigned char* b = &buf[at];
    for (int k = 0; k < 3; ++k) store_le<std::int32_t>(b + 4 * k, q[i][k]);
    store_le<std::uint16_t>(b + 12, p.intensity.empty() ? 0 : p.intensity[i]);
    const unsigned rn = p.return_number.empty() ? 1 : p.return_number[i];
    const unsigned nr = p.number_of_returns.empty() ? 1 : p.number_of_returns[i];
    const unsigned fl = p.flags.empty() ? 0 : p.flags[i];
    const unsigned cls = p.classification.empty() ? 0 : p.classification[i];
    const double angle = p.scan_angle_deg.empty() ? 0.0 : p.scan_angle_deg[i];
    if (legacy) {
      b[14] = static_cast<unsigned char>((rn & 7) | ((nr & 7) << 3) | (((fl >> 4) & 3) << 6));
      b[15] = static_cast<unsigned char>((cls & 0x1F) | ((fl & 7) << 5));
      b[16] = static_cast<unsigned char>(static_cast<std::int8_t>(std::clamp(std::round(angle), -90.0, 90.0)));
      b[17] = p.user_data.empty() ? 0 : p.user_data[i];
      store_le<std::uint16_t>(b + 18, p.point_source_id.empty() ? 0 : p.point_source_id[i]);
    } else {
      b[14] = static_cast<unsigned char>((rn & 15) | ((nr & 15) << 4));
      b[15] = static_cast<unsigned char>((fl & 0x0F) | (((fl >> 6) & 3) << 4) | (((fl >> 4) & 3) << 6));
      b[16] = static_cast<unsigned char>(cls);
      b[17] = p.user_data.empty() ? 0 : p.user_data[i];
      store_le<std::int16_t>(
          b + 18, static_cast<std::int16_t>(std::clamp(std::round(angle / kScanAngleStep14), -30000.0, 30000.0)));
      store_le<std::uint16_t>(b + 20, p.point_source_id.empty() ? 0 : p.point_source_id[i]);
    }
    if (format_has_gps(f)) store_le<double>(b + gps_at, p.gps_time.empty() ? 0.0 : p.gps_time[i]);
    if (format_has_rgb(f) && !p.rgb.empty()) {
      for (int c = 0; c < 3; ++c) store_le<std::uint16_t>(b + rgb_at + 2 * c, p.rgb[i][c]);
    }
    if (format_has_nir(f) && !p.nir.empty()) store_le<std::uint16_t>(b + 36, p.nir[i]);
    if (buf.size() >= kChunkPoints * rec) {
      out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    }
  }
  out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
}

void write_las(const std::string& path, const LasPoints& points, const LasWriteOptions& options) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open the file for writing");
  write_las(out, points, options);
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
}

// ---------------------------------------------------------------- clouds
std::uint8_t asprs_class_from_label(sensors::Label l) {
  switch (l) {
    case sensors::Label::kUnknown: return 1;
    case sensors::Label::kGround: return 2;
    case sensors::Label::kBuilding: return 6;
    case sensors::Label::kVegetation: return 5;
    case sensors::Label::kPerson: return 64;
    case sensors::Label::kVehicle: return 65;
    case sensors::Label::kOther: return 66;
  }
  return 1;
}

sensors::Label label_from_asprs_class(std::uint8_t c) {
  switch (c) {
    case 0:
    case 1: return sensors::Label::kUnknown;
    case 2: return sensors::Label::kGround;
    case 3:
    case 4:
    case 5: return sensors::Label::kVegetation;
    case 6: return sensors::Label::kBuilding;
    case 64: return sensors::Label::kPerson;
    case 65: return sensors::Label::kVehicle;
    default: return sensors::Label::kOther;
  }
}

namespace {
float to_float(double v) {
  constexpr double m = std::numeric_limits<float>::max();
  return v > m ? std::numeric_limits<float>::infinity() : v < -m ? -std::numeric_limits<float>::infinity()
                                                                 : static_cast<float>(v);
}

void append_cloud(const LasPoints& p, const Eigen::Vector3d& origin, sensors::PointCloud& c) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3d m = p.xyz[i] - origin;
    c.xyz.emplace_back(to_float(m.x()), to_float(m.y()), to_float(m.z()));
    c.intensity.push_back(p.intensity.empty() ? 0.f : static_cast<float>(p.intensity[i]));
    c.label.push_back(static_cast<std::uint8_t>(
        label_from_asprs_class(p.classification.empty() ? std::uint8_t{0} : p.classification[i])));
  }
}
}  // namespace

sensors::PointCloud las_to_cloud(const LasPoints& points, const Eigen::Vector3d& origin) {
  sensors::PointCloud c;
  c.reserve(points.size());
  append_cloud(points, origin, c);
  return c;
}

sensors::PointCloud read_las_cloud(const std::string& path, const Eigen::Vector3d& origin, LasHeader* header_out) {
  LasReader reader(path);
  if (header_out) *header_out = reader.header();
  sensors::PointCloud c;
  const auto n = static_cast<std::size_t>(reader.points_left());
  c.xyz.reserve(n);
  c.intensity.reserve(n);
  c.label.reserve(n);
  LasPoints chunk;
  while (reader.read(chunk, kChunkPoints) > 0) append_cloud(chunk, origin, c);
  return c;
}

void write_las_cloud(const std::string& path, const sensors::PointCloud& cloud, const Eigen::Vector3d& origin,
                     const LasWriteOptions& options) {
  cloud.check_consistent();
  LasPoints p;
  const std::size_t n = cloud.size();
  p.xyz.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.xyz[i] = origin + cloud.xyz[i].cast<double>();
  if (cloud.has_intensity()) {
    p.intensity.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const float v = cloud.intensity[i];
      p.intensity[i] = std::isnan(v) ? 0 : static_cast<std::uint16_t>(std::clamp(std::round(v), 0.f, 65535.f));
    }
  }
  if (cloud.has_label()) {
    p.classification.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t l = cloud.label[i];
      p.classification[i] = l < sensors::kNumLabels ? asprs_class_from_label(static_cast<sensors::Label>(l))
                                                    : asprs_class_from_label(sensors::Label::kOther);
    }
  }
  if (cloud.has_time()) p.gps_time.assign(cloud.time_s.begin(), cloud.time_s.end());
  write_las(path, p, options);
}

}  // namespace georeg::io
