#pragma once
// PLY point files (Turk 1994 format): ASCII, binary little- and big-endian.
// Generic element/property tables plus the two concrete uses of DESIGN.md §5:
// scan files of the dataset folder and map files in world coordinates.
#include <Eigen/Core>

#include <iosfwd>
#include <string>
#include <vector>

#include "georeg/io/pointfile_table.h"
#include "georeg/sensors/point_cloud.h"

namespace georeg::io {

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

/// A list property ("property list uchar int vertex_indices"): one variable-
/// length list per element row, stored flat. Row r holds
/// items[offsets[r] .. offsets[r+1]).
struct PlyListProperty {
  std::string name;
  ScalarType count_type = ScalarType::kUInt8;
  ScalarType item_type = ScalarType::kInt32;
  std::vector<std::size_t> offsets{0};  ///< rows + 1 entries
  std::vector<double> items;
};

/// One element ("element vertex 1234"). Scalar properties are the columns of
/// `scalars` (typed); list properties are kept separately. `property_order`
/// records the header order (names of scalars and lists) for faithful writing;
/// when empty, scalars are written first, then lists.
struct PlyElement {
  std::string name;
  std::size_t count = 0;
  PointTable scalars;
  std::vector<PlyListProperty> lists;
  std::vector<std::string> property_order;
};

struct PlyFile {
  PlyFormat format = PlyFormat::kBinaryLittleEndian;
  std::vector<std::string> comments;  ///< "comment" lines, without the keyword
  std::vector<std::string> obj_info;  ///< "obj_info" lines, without the keyword
  std::vector<PlyElement> elements;

  const PlyElement* find(const std::string& element) const;
  PlyElement* find(const std::string& element);
};

struct PlyReadOptions {
  /// Elements to keep; empty keeps all. Others are parsed past (lists included) and dropped.
  std::vector<std::string> elements;
};

/// Reads any PLY file. Throws georeg::InputError (file + line of the header, or
/// byte offset of the body, + what was expected) on malformed input.
PlyFile read_ply(const std::string& path, const PlyReadOptions& options = {});
/// In-memory entry point (fuzzing, tests); `name` is used in error messages.
PlyFile read_ply(std::istream& in, const std::string& name, const PlyReadOptions& options = {});

/// Writes `file` in file.format. Throws std::invalid_argument for an
/// inconsistent PlyFile (column length != element count, 64-bit integer column).
void write_ply(const std::string& path, const PlyFile& file);
void write_ply(std::ostream& out, const PlyFile& file);

// ---- Scan files of the dataset folder (DESIGN.md §5) ----------------------
// Binary little-endian PLY with x y z float32 (lidar frame), t float32 (s since
// scan start), ring uint16, label uint8 (when known); intensity float32 optional.
// Reading accepts any PLY with a "vertex" element and x y z of any type; the
// optional fields are taken when present (t or time or timestamp, ring or
// channel, label, intensity).
sensors::PointCloud read_scan_ply(const std::string& path);
sensors::PointCloud read_scan_ply(std::istream& in, const std::string& name);
void write_scan_ply(const std::string& path, const sensors::PointCloud& cloud);
void write_scan_ply(std::ostream& out, const sensors::PointCloud& cloud);
/// The PLY table for a cloud (what write_scan_ply writes).
PlyFile scan_to_ply(const sensors::PointCloud& cloud);
/// A cloud from the "vertex" element of a PLY file (see read_scan_ply).
sensors::PointCloud ply_to_cloud(const PlyFile& file, const std::string& name);

// ---- Map files (DESIGN.md §5: PLY with double x y z) -----------------------
struct MapPlyInfo {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< map frame origin in the world CRS
  std::string crs;                                   ///< e.g. "EPSG:25832"; written as "comment crs …"
};
/// Writes the cloud (map frame) as world coordinates x y z float64 = origin + xyz,
/// label uint8, and intensity / t / ring when present. The CRS and origin are
/// recorded as comments ("comment crs EPSG:25832", "comment origin x y z").
void write_map_ply(const std::string& path, const sensors::PointCloud& map_cloud, const MapPlyInfo& info);
/// Reads a map PLY back into the map frame of `origin` (subtracted in double
/// before the float conversion, so mm survive). `info_out` (optional) receives the crs/origin comments.
sensors::PointCloud read_map_ply(const std::string& path, const Eigen::Vector3d& origin,
                                 MapPlyInfo* info_out = nullptr);

}  // namespace georeg::io
