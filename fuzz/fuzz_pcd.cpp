// libFuzzer target: the PCD reader (ascii, binary, binary_compressed/LZF) and
// the cloud conversion on arbitrary bytes. Any exception other than
// georeg::InputError, any crash, leak or UB is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "georeg/common/error.h"
#include "georeg/io/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    std::istringstream in(bytes);
    const georeg::io::PcdFile f = georeg::io::read_pcd(in, "fuzz.pcd");
    if (f.table.has("x") && f.table.has("y") && f.table.has("z")) {
      georeg::io::CloudFieldConfig cfg;
      cfg.read_labels = false;
      (void)georeg::io::pcd_to_cloud(f, "fuzz.pcd", cfg);
    }
  } catch (const georeg::InputError&) {
  }
  return 0;
}
