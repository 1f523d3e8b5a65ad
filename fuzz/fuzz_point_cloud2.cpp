// libFuzzer target: sensor_msgs/PointCloud2 decoding (bag/point_cloud2.h) on
// arbitrary layouts — field names, offsets, datatypes, steps, byte order and
// data. Anything but an InputError (or a clean decode) is a finding.
#include <cstddef>
#include <cstdint>

#include "georeg/bag/point_cloud2.h"
#include "georeg/common/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace georeg::bag;
  static const char* const kNames[] = {"x", "y", "z", "t", "time", "ring", "intensity", "label"};
  if (size < 8) return 0;
  MsgPointCloud2 m;
  m.header.stamp = data[0] * 0.5;
  m.width = data[1] % 64;
  m.height = 1 + data[2] % 4;
  m.point_step = data[3];
  m.is_bigendian = (data[4] & 1) != 0;
  const std::size_t fields = data[5] % 9;
  m.row_step = m.width * m.point_step + data[6] % 8 - (data[6] & 8 ? 4 : 0);
  PointCloud2Config c;
  c.missing_time = (data[7] & 1) != 0 ? MissingPointTime::kAzimuth : MissingPointTime::kError;
  c.point_time = (data[7] & 2) != 0 ? PointTime::kAbsolute : PointTime::kRelative;
  c.rotation = (data[7] & 4) != 0 ? Rotation::kCounterClockwise : Rotation::kClockwise;
  std::size_t at = 8;
  for (std::size_t f = 0; f < fields && at + 3 <= size; ++f, at += 3)
    m.fields.push_back({kNames[data[at] % 8], data[at + 1], static_cast<std::uint8_t>(data[at + 2] % 11), 1});
  m.data.assign(data + at, data + size);
  try {
    const DecodedCloud d = decode_point_cloud2(m, c, "fuzz.bag", "message 0");
    d.cloud.check_consistent();
    for (const float t : d.cloud.time_s)
      if (!(t >= 0.0f)) __builtin_trap();  // times are >= 0 after the stamp moved back
  } catch (const georeg::InputError&) {
  }
  return 0;
}
