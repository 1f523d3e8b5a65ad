// libFuzzer target: the LAS reader (header, VLRs/EVLRs, points in small
// chunks) on arbitrary bytes. Any exception other than georeg::InputError,
// any crash, leak or UB is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "georeg/common/error.h"
#include "georeg/io/las.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    std::istringstream in(bytes);
    georeg::io::LasReader reader(in, "fuzz.las");
    georeg::io::LasPoints chunk;
    while (reader.read(chunk, 7) > 0) (void)georeg::io::las_to_cloud(chunk, reader.header().offset);
  } catch (const georeg::InputError&) {
  }
  return 0;
}
