#pragma once
// Conversion of a generic point table (PLY vertex element, PCD fields) into a
// sensors::PointCloud: which column is what, and time units.
#include <string>

#include "georeg/io/pointfile_table.h"
#include "georeg/sensors/point_cloud.h"

namespace georeg::io {

/// How point-file columns become PointCloud fields.
/// Columns: x y z (required, any type); time from the first of t, time,
/// time_stamp, timestamp; ring from ring or channel; intensity; label.
struct CloudFieldConfig {
  /// Unit of the time column: "auto" (floating-point columns are seconds,
  /// integer columns nanoseconds: Ouster `t`, nebula `time_stamp`), "s", "ms", "us", "ns".
  std::string time_unit = "auto";
  /// "auto": subtract the smallest time when the times (in s) exceed
  /// absolute_time_threshold_s, i.e. are clock readings, not offsets since
  /// scan start; "keep": use as is; "min": always subtract the smallest time.
  std::string time_origin = "auto";
  /// Times above this [s] are absolute clock readings (no scan lasts 10^6 s).
  double absolute_time_threshold_s = 1e6;
  /// Drop points with a NaN/inf coordinate (organized clouds mark misses so).
  bool drop_non_finite = true;
  /// Read the `label` column (values must be DESIGN.md §5 labels 0..6).
  bool read_labels = true;
};

template <class V>
void describe(V& v, CloudFieldConfig& c) {
  v.field("time_unit", c.time_unit,
          "unit of the per-point time column: auto (float = s, integer = ns), s, ms, us, ns");
  v.field("time_origin", c.time_origin,
          "auto (subtract the minimum when times look absolute), keep, min (always subtract the minimum)");
  v.field("absolute_time_threshold_s", c.absolute_time_threshold_s,
          "point times above this [s] are absolute clock readings (time_origin auto)");
  v.field("drop_non_finite", c.drop_non_finite, "drop points with NaN/inf coordinates");
  v.field("read_labels", c.read_labels, "read the 'label' column (values 0..6, DESIGN.md §5)");
}

/// What the conversion did.
struct CloudConversionStats {
  double time_offset_s = 0.0;          ///< subtracted from every point time (time_origin)
  std::size_t dropped_non_finite = 0;  ///< points removed for NaN/inf coordinates
  std::string time_column, ring_column;  ///< columns used ("" when none)
};

/// Builds a cloud from table columns (see CloudFieldConfig). Throws
/// georeg::InputError naming `source` and the field for a missing x/y/z, a
/// ring outside 0..65535 or not integral, a label outside 0..6, a bad unit.
sensors::PointCloud table_to_cloud(const PointTable& table, const std::string& source,
                                   const CloudFieldConfig& config = {}, CloudConversionStats* stats = nullptr);

}  // namespace georeg::io
