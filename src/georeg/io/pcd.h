#pragma once
// PCD point files (Point Cloud Library format, v0.6/v0.7): DATA ascii, binary
// and binary_compressed (LZF, see pointfile_lzf.h).
#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "georeg/io/pointfile_cloud.h"
#include "georeg/io/pointfile_table.h"
#include "georeg/sensors/point_cloud.h"

namespace georeg::io {

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };

/// One FIELDS entry with its SIZE/TYPE/COUNT.
struct PcdField {
  std::string name;
  ScalarType type = ScalarType::kFloat32;
  std::size_t count = 1;
};

struct PcdHeader {
  std::string version = "0.7";
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1;  ///< height > 1: organized cloud (row-major)
  std::array<double, 7> viewpoint{0, 0, 0, 1, 0, 0, 0};  ///< tx ty tz qw qx qy qz
  std::uint64_t points = 0;
  PcdEncoding encoding = PcdEncoding::kBinary;
  std::size_t point_size() const;  ///< bytes per point (sum of size × count)
};

/// A PCD file. Each field is a column of its type; a field with COUNT k > 1
/// becomes the columns name_0 … name_{k-1}; PCL's padding field "_" is dropped.
struct PcdFile {
  PcdHeader header;
  PointTable table;
};

/// Reads a PCD file. Throws georeg::InputError naming the file and the header
/// line, data line or byte offset, and what was expected.
PcdFile read_pcd(const std::string& path);
/// In-memory entry point (fuzzing, tests); `name` is used in error messages.
PcdFile read_pcd(std::istream& in, const std::string& name);

/// Writes every table column as one field of COUNT 1 (64-bit integers as
/// I/U 8), WIDTH = rows, HEIGHT = 1 (little-endian host order, as PCL).
void write_pcd(const std::string& path, const PointTable& table, PcdEncoding encoding);
void write_pcd(std::ostream& out, const PointTable& table, PcdEncoding encoding);

/// The cloud of a PCD file (ring from ring/channel, time from t/time/
/// time_stamp/timestamp; units per CloudFieldConfig: float = s, integer = ns).
sensors::PointCloud pcd_to_cloud(const PcdFile& file, const std::string& name, const CloudFieldConfig& config = {},
                                 CloudConversionStats* stats = nullptr);
sensors::PointCloud read_pcd_cloud(const std::string& path, const CloudFieldConfig& config = {},
                                   CloudConversionStats* stats = nullptr);

}  // namespace georeg::io
