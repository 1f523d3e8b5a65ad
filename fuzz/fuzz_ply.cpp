// libFuzzer target: the PLY reader (generic tables, then the scan conversion)
// on arbitrary bytes. Any exception other than georeg::InputError, any crash,
// leak or UB is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "georeg/common/error.h"
#include "georeg/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    std::istringstream in(bytes);
    const georeg::io::PlyFile f = georeg::io::read_ply(in, "fuzz.ply");
    if (f.find("vertex")) (void)georeg::io::ply_to_cloud(f, "fuzz.ply");
    // Whatever was read must write back out (comments with a bare CR inside
    // a line are the one thing the writer refuses, by design).
    std::ostringstream out;
    try {
      georeg::io::write_ply(out, f);
    } catch (const std::invalid_argument& e) {
      if (std::string(e.what()).find("line break") == std::string::npos) throw;
    }
  } catch (const georeg::InputError&) {
  }
  return 0;
}
