#pragma once
// ASPRS LAS 1.2 / 1.3 / 1.4 point files, uncompressed, point data record
// formats 0–3 and 6–8: streaming reader, writer with mm-preserving scale and
// offset, the CRS as an OGC WKT VLR (LAS 1.4) and/or a GeoKey EPSG code.
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "georeg/sensors/point_cloud.h"

namespace georeg::io {

/// A variable length record (VLR, in the header) or extended VLR (EVLR, after the points, LAS 1.4).
struct LasVlr {
  std::string user_id;      ///< e.g. "LASF_Projection"
  std::uint16_t record_id = 0;  ///< e.g. 2112 (OGC WKT), 34735 (GeoKeyDirectory)
  std::string description;
  std::vector<unsigned char> data;
  bool extended = false;    ///< an EVLR
};

/// The public header block, with the point count resolved (the 64-bit count of
/// LAS 1.4 or the legacy 32-bit one) and the CRS found in the VLRs.
struct LasHeader {
  std::uint8_t version_major = 1, version_minor = 4;
  std::uint16_t file_source_id = 0;
  std::uint16_t global_encoding = 0;  ///< bit 0: adjusted standard GPS time; bit 4: CRS is WKT
  std::array<unsigned char, 16> guid{};
  std::string system_identifier, generating_software;
  std::uint16_t creation_day = 0, creation_year = 0;
  std::uint16_t header_size = 0;
  std::uint32_t offset_to_point_data = 0;
  std::uint32_t number_of_vlrs = 0;
  std::uint8_t point_format = 6;
  std::uint16_t point_record_length = 0;
  std::uint64_t point_count = 0;
  std::array<std::uint64_t, 15> points_by_return{};  ///< returns 1..15 (1..5 before LAS 1.4)
  Eigen::Vector3d scale = Eigen::Vector3d::Constant(0.001);
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  std::uint64_t waveform_start = 0;  ///< LAS 1.3+
  std::uint64_t evlr_start = 0;      ///< LAS 1.4
  std::uint32_t number_of_evlrs = 0;
  std::vector<LasVlr> vlrs;  ///< VLRs, then EVLRs
  std::string wkt;           ///< OGC WKT of the CRS (record 2112), "" when none
  int epsg = 0;              ///< ProjectedCSType / GeographicType GeoKey, 0 when none

  bool has_gps_time() const;
  bool has_rgb() const;
  bool has_nir() const;
};

/// Bytes of one point of a format (0–3, 6–8); 0 for unsupported formats.
std::size_t las_point_size(int point_format);

/// Points of a LAS file as arrays. xyz, intensity, return_number,
/// number_of_returns, classification, flags, scan_angle_deg, user_data and
/// point_source_id always have one entry per point; gps_time, rgb and nir are
/// empty unless the format carries them (1, 3, 6–8 / 2, 3, 7, 8 / 8).
struct LasPoints {
  std::vector<Eigen::Vector3d> xyz;  ///< world CRS [m] = integer · scale + offset
  std::vector<std::uint16_t> intensity;
  std::vector<std::uint8_t> return_number, number_of_returns;
  /// ASPRS class: 8 bit for formats 6–8, the low 5 bits for 0–3.
  std::vector<std::uint8_t> classification;
  /// bit 0 synthetic, 1 key-point, 2 withheld, 3 overlap (6–8 only),
  /// bit 4 scan direction, bit 5 edge of flight line; bits 6–7 scanner channel (6–8).
  std::vector<std::uint8_t> flags;
  std::vector<float> scan_angle_deg;  ///< formats 0–3: whole degrees; 6–8: 0.006° steps
  std::vector<std::uint8_t> user_data;
  std::vector<std::uint16_t> point_source_id;
  std::vector<double> gps_time;
  std::vector<std::array<std::uint16_t, 3>> rgb;
  std::vector<std::uint16_t> nir;

  std::size_t size() const { return xyz.size(); }
  void clear();
  void reserve(std::size_t n);
  /// Throws std::invalid_argument naming an array whose length differs.
  void check_consistent() const;
};

/// Streaming reader: the header is read and validated on construction, the
/// points in chunks (memory = one chunk). Throws georeg::InputError naming the
/// file, the byte offset and what was expected, for: bad signature, unknown
/// version, header too small for its version, VLRs overrunning the point data,
/// point data offset or point records beyond the end of the file, a point
/// record length too small for the format, unsupported (or LAZ-compressed)
/// point formats, formats 6–8 before LAS 1.4, zero/NaN/inf scale, NaN/inf
/// offset or bounds, min > max, legacy and 64-bit counts that disagree.
class LasReader {
 public:
  explicit LasReader(const std::string& path);
  /// In-memory/stream entry point; `in` must outlive the reader.
  LasReader(std::istream& in, const std::string& name);
  ~LasReader();
  LasReader(const LasReader&) = delete;
  LasReader& operator=(const LasReader&) = delete;

  const LasHeader& header() const { return header_; }
  std::uint64_t points_left() const { return header_.point_count - done_; }
  /// Replaces `out` by the next up to max_points points; returns how many (0 at the end).
  std::size_t read(LasPoints& out, std::size_t max_points);

 private:
  void open();
  struct Impl;
  std::unique_ptr<std::istream> file_;
  std::unique_ptr<Impl> impl_;
  LasHeader header_;
  std::uint64_t done_ = 0;
};

struct LasFile {
  LasHeader header;
  LasPoints points;
};
/// Reads the whole file (LasReader in chunks).
LasFile read_las(const std::string& path);
LasFile read_las(std::istream& in, const std::string& name);

struct LasWriteOptions {
  int version_minor = 4;  ///< 2, 3 or 4
  /// -1: the smallest format that holds the given arrays (1.4: 6/7/8; 1.2/1.3: 0–3).
  int point_format = -1;
  Eigen::Vector3d scale = Eigen::Vector3d::Constant(0.001);  ///< 1 mm
  /// NaN (default): per axis the minimum coordinate rounded down to a whole
  /// metre, so projected coordinates (10^6 m) keep mm in 32-bit integers.
  Eigen::Vector3d offset = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::string wkt;  ///< CRS as OGC WKT: a 2112 VLR + global encoding bit 4 (needs LAS 1.4)
  int epsg = 0;     ///< > 0: also a GeoKeyDirectory VLR with this projected CRS code (old readers)
  bool adjusted_gps_time = false;  ///< global encoding bit 0: gps_time is GPS time − 10^9 s
  std::string system_identifier = "georeg";
  std::string generating_software = "georeg";
  std::uint16_t file_source_id = 0;
  std::uint16_t creation_day = 0, creation_year = 0;  ///< 0 = not recorded (keeps output deterministic)
};

/// Writes the points. Throws std::invalid_argument for inconsistent arrays,
/// non-finite coordinates, coordinates out of the 32-bit range of scale/offset,
/// a class > 31 for formats 0–3, a format without an array that is given
/// (e.g. gps_time with format 0) or WKT with LAS < 1.4.
void write_las(const std::string& path, const LasPoints& points, const LasWriteOptions& options = {});
void write_las(std::ostream& out, const LasPoints& points, const LasWriteOptions& options = {});

// ---- Clouds in the map frame <-> LAS in the world CRS ----------------------
/// georeg labels (DESIGN.md §5) → ASPRS classes: unknown 1 (unclassified),
/// ground 2, building 6, vegetation 5 (high vegetation), person 64, vehicle 65,
/// other 66 (64–66: user-definable range of LAS 1.4).
std::uint8_t asprs_class_from_label(sensors::Label label);
/// ASPRS class → label: 2 ground, 6 building, 3/4/5 vegetation, 64 person,
/// 65 vehicle, 0/1 unknown, anything else other.
sensors::Label label_from_asprs_class(std::uint8_t asprs_class);

/// Points (world CRS) → cloud in the map frame of `origin` (subtracted in
/// double), intensity as float and label from the class. GPS time is not a
/// scan-relative time and is not copied.
sensors::PointCloud las_to_cloud(const LasPoints& points, const Eigen::Vector3d& origin);
/// Streams a LAS file into a map-frame cloud (memory: the cloud plus one chunk).
sensors::PointCloud read_las_cloud(const std::string& path, const Eigen::Vector3d& origin,
                                   LasHeader* header_out = nullptr);
/// Writes a map-frame cloud as world coordinates origin + xyz, class from label,
/// intensity (clamped to 0..65535), time_s as gps_time when present.
void write_las_cloud(const std::string& path, const sensors::PointCloud& map_cloud, const Eigen::Vector3d& origin,
                     const LasWriteOptions& options = {});

}  // namespace georeg::io
