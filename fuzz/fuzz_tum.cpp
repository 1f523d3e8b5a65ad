// libFuzzer target: the TUM trajectory reader on arbitrary bytes. Only
// georeg::InputError may escape; whatever is read must write back and read
// again to the same poses, bit for bit.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "georeg/common/error.h"
#include "georeg/io/tum.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  georeg::sensors::Trajectory tr;
  try {
    std::istringstream in(bytes);
    tr = georeg::io::read_tum(in, "fuzz.tum");
  } catch (const georeg::InputError&) {
    return 0;
  }
  std::stringstream out;
  georeg::io::write_tum(out, tr);
  const georeg::sensors::Trajectory back = georeg::io::read_tum(out, "rewritten.tum");
  if (back.size() != tr.size()) std::abort();
  for (std::size_t i = 0; i < tr.size(); ++i)
    if (back[i].t != tr[i].t || back[i].p != tr[i].p || back[i].q.coeffs() != tr[i].q.coeffs()) std::abort();
  return 0;
}
