// libFuzzer target: the CSV reader on arbitrary bytes. Only georeg::InputError
// may escape. Every row read must write back (CsvWriter) and read again to
// the same fields; every field that parses as a number must format and parse
// back to the same double.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "georeg/common/error.h"
#include "georeg/io/csv.h"
#include "georeg/io/number_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  try {
    std::istringstream in(bytes);
    georeg::io::CsvReader r(in, "fuzz.csv");
    header = r.header();
    while (r.next()) {
      std::vector<std::string> row;
      for (std::size_t c = 0; c < r.num_fields(); ++c) {
        row.push_back(r.field(c));
        double v = 0;
        if (georeg::io::parse_double_text(r.field(c), v)) {
          double back = 0;
          if (!georeg::io::parse_double_text(georeg::io::format_shortest(v), back)) std::abort();
          if (!(back == v || (std::isnan(back) && std::isnan(v)))) std::abort();
          if (r.get_double(c) != v && !std::isnan(v)) std::abort();
        }
      }
      rows.push_back(std::move(row));
    }
  } catch (const georeg::InputError&) {
    return 0;
  }
  std::stringstream out;
  {
    georeg::io::CsvWriter w(out, header);
    for (const auto& row : rows) {
      for (const auto& f : row) w.add(std::string_view(f));
      w.end_row();
    }
    w.close();
  }
  georeg::io::CsvReader r(out, "rewritten.csv");
  if (r.header() != header) std::abort();
  std::size_t i = 0;
  while (r.next()) {
    if (i >= rows.size()) std::abort();
    for (std::size_t c = 0; c < r.num_fields(); ++c)
      if (r.field(c) != rows[i][c]) std::abort();
    ++i;
  }
  if (i != rows.size()) std::abort();
  return 0;
}
