#include "georeg/io/pcd.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "georeg/common/error.h"
#include "georeg/io/pointfile_binary.h"
#include "georeg/io/pointfile_lzf.h"

namespace georeg::io {

std::size_t PcdHeader::point_size() const {
  std::size_t s = 0;
  for (const auto& f : fields) s += scalar_size(f.type) * f.count;
  return s;
}

namespace {

using detail::ByteReader;

using detail::kBlockBytes;
using detail::kMaxToken;
using detail::parse_ascii_scalar;
using detail::split_ws;
/// Longest COUNT accepted for one field, and most values per point in all
/// (PCL's largest descriptors have a few hundred; each value is a column).
constexpr std::size_t kMaxFieldCount = 1 << 16;
constexpr std::size_t kMaxValuesPerPoint = 1 << 16;

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

template <class T>
bool parse_uint(const std::string& s, T& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

std::optional<ScalarType> pcd_type(char type, std::size_t size) {
  switch (type) {
    case 'I':
      return size == 1 ? ScalarType::kInt8 : size == 2 ? ScalarType::kInt16 : size == 4 ? ScalarType::kInt32
             : size == 8 ? std::optional(ScalarType::kInt64) : std::nullopt;
    case 'U':
      return size == 1 ? ScalarType::kUInt8 : size == 2 ? ScalarType::kUInt16 : size == 4 ? ScalarType::kUInt32
             : size == 8 ? std::optional(ScalarType::kUInt64) : std::nullopt;
    case 'F':
      return size == 4 ? ScalarType::kFloat32 : size == 8 ? std::optional(ScalarType::kFloat64) : std::nullopt;
    default: return std::nullopt;
  }
}

char pcd_type_char(ScalarType t) { return is_float(t) ? 'F' : is_signed(t) ? 'I' : 'U'; }

struct ParsedHeader {
  PcdHeader h;
  std::size_t lines = 0;  // header lines including DATA
};

ParsedHeader parse_pcd_header(ByteReader& r) {
  const std::string& src = r.source();
  ParsedHeader out;
  PcdHeader& h = out.h;
  std::size_t n = 0;
  auto err = [&](const std::string& m) { return InputError(src, InputError::line(n), m); };
  std::vector<std::string> names, sizes, types, counts;
  bool have_width = false, have_height = false, have_points = false, have_data = false;
  std::string line;
  while (!have_data && r.getline(line, detail::kMaxHeaderLine, "PCD header line")) {
    ++n;
    const auto w = split_ws(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string key = upper(w[0]);
    const std::vector<std::string> args(w.begin() + 1, w.end());
    auto one_uint = [&](std::uint64_t& v) {
      if (args.size() != 1 || !parse_uint(args[0], v)) throw err("expected '" + key + " <non-negative integer>'");
    };
    if (key == "VERSION") {
      if (args.size() != 1) throw err("expected 'VERSION <0.6|0.7>'");
      h.version = args[0];
    } else if (key == "FIELDS" || key == "COLUMNS") {
      if (args.empty()) throw err("FIELDS lists no field");
      names = args;
    } else if (key == "SIZE") {
      sizes = args;
    } else if (key == "TYPE") {
      types = args;
    } else if (key == "COUNT") {
      counts = args;
    } else if (key == "WIDTH") {
      one_uint(h.width);
      have_width = true;
    } else if (key == "HEIGHT") {
      one_uint(h.height);
      have_height = true;
    } else if (key == "POINTS") {
      one_uint(h.points);
      have_points = true;
    } else if (key == "VIEWPOINT") {
      if (args.size() != 7) throw err("expected 'VIEWPOINT tx ty tz qw qx qy qz' (7 numbers)");
      for (std::size_t k = 0; k < 7; ++k) {
        const char* b = args[k].data();
        const auto [p, ec] = std::from_chars(b, b + args[k].size(), h.viewpoint[k]);
        if (ec != std::errc() || p != b + args[k].size() || !std::isfinite(h.viewpoint[k])) {
          throw err("VIEWPOINT value '" + args[k] + "' is not a finite number");
        }
      }
    } else if (key == "DATA") {
      if (args.size() != 1) throw err("expected 'DATA <ascii|binary|binary_compressed>'");
      if (args[0] == "ascii") {
        h.encoding = PcdEncoding::kAscii;
      } else if (args[0] == "binary") {
        h.encoding = PcdEncoding::kBinary;
      } else if (args[0] == "binary_compressed") {
        h.encoding = PcdEncoding::kBinaryCompressed;
      } else {
        throw err("unknown DATA '" + args[0] + "', expected ascii, binary or binary_compressed");
      }
      have_data = true;
    } else {
      throw err("unknown header keyword '" + w[0] +
                "', expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS or DATA");
    }
  }
  if (!have_data) {
    if (n == 0) {
      n = 1;
      throw err("empty file: expected a PCD header");
    }
    throw err("unexpected end of file in the header: expected a 'DATA' line");
  }
  if (names.empty()) throw err("header has no FIELDS line");
  if (sizes.size() != names.size()) {
    throw err("SIZE has " + std::to_string(sizes.size()) + " entries, FIELDS " + std::to_string(names.size()));
  }
  if (types.size() != names.size()) {
    throw err("TYPE has " + std::to_string(types.size()) + " entries, FIELDS " + std::to_string(names.size()));
  }
  if (!counts.empty() && counts.size() != names.size()) {
    throw err("COUNT has " + std::to_string(counts.size()) + " entries, FIELDS " + std::to_string(names.size()));
  }
  if (!have_width) throw err("header has no WIDTH line");
  if (!have_height) h.height = 1;
  for (std::size_t k = 0; k < names.size(); ++k) {
    PcdField f;
    f.name = names[k];
    std::size_t size = 0;
    if (!parse_uint(sizes[k], size)) throw err("SIZE of field '" + f.name + "' is '" + sizes[k] + "', not a number");
    if (types[k].size() != 1) throw err("TYPE of field '" + f.name + "' is '" + types[k] + "', expected I, U or F");
    const auto t = pcd_type(types[k][0], size);
    if (!t) {
      throw err("field '" + f.name + "': TYPE " + types[k] + " with SIZE " + sizes[k] +
                " is not supported, expected I/U with 1, 2, 4, 8 or F with 4, 8");
    }
    f.type = *t;
    if (!counts.empty()) {
      if (!parse_uint(counts[k], f.count) || f.count == 0 || f.count > kMaxFieldCount) {
        throw err("COUNT of field '" + f.name + "' is '" + counts[k] + "', expected 1.." +
                  std::to_string(kMaxFieldCount));
      }
    }
    h.fields.push_back(f);
  }
  std::size_t values = 0;
  for (const auto& f : h.fields) values += f.count;
  if (values > kMaxValuesPerPoint) {
    throw err("FIELDS × COUNT gives " + std::to_string(values) + " values per point, at most " +
              std::to_string(kMaxValuesPerPoint) + " are supported");
  }
  if (h.height != 0 && h.width > std::numeric_limits<std::uint64_t>::max() / h.height) {
    throw err("WIDTH × HEIGHT overflows");
  }
  if (!have_points) h.points = h.width * h.height;
  if (h.points != h.width * h.height) {
    throw err("POINTS " + std::to_string(h.points) + " disagrees with WIDTH × HEIGHT = " +
              std::to_string(h.width) + " × " + std::to_string(h.height));
  }
  out.lines = n;
  return out;
}

/// Columns of the table for the header fields, pre-sized to `rows`; returns,
/// per field component, the column (nullptr for padding "_").
std::vector<Column*> make_columns(const PcdHeader& h, std::size_t rows, PointTable& t, const std::string& src) {
  std::vector<std::pair<std::string, ScalarType>> cols;  // one per field component, "" for padding
  for (const auto& f : h.fields) {
    for (std::size_t c = 0; c < f.count; ++c) {
      if (f.name == "_") {
        cols.emplace_back("", f.type);
      } else {
        cols.emplace_back(f.count == 1 ? f.name : f.name + "_" + std::to_string(c), f.type);
      }
    }
  }
  for (const auto& [name, type] : cols) {
    if (name.empty()) continue;
    if (t.has(name)) throw InputError(src, InputError::field(name), "field named twice in FIELDS");
    t.add(Column(name, type, rows));
  }
  // Pointers after all adds (the vector of columns no longer reallocates).
  std::vector<Column*> ptrs;
  for (const auto& c : cols) ptrs.push_back(c.first.empty() ? nullptr : t.find(c.first));
  return ptrs;
}

/// Checks that `points` records of `record` bytes fit into what is left.
void check_fits(ByteReader& r, std::uint64_t points, std::uint64_t record, const std::string& what) {
  if (record == 0) return;
  if (points > std::numeric_limits<std::uint64_t>::max() / record) {
    r.fail(r.offset(), "POINTS × point size overflows");
  }
  const auto left = r.remaining();
  if (left && points * record > *left) {
    r.fail(r.offset(), std::to_string(points) + " points need " + std::to_string(points * record) + " bytes of " +
                           what + ", only " + std::to_string(*left) + " are left: file truncated or POINTS wrong");
  }
}

void expect_end(ByteReader& r, const std::string& after) {
  if (!r.at_end()) {
    const auto left = r.remaining();
    r.fail(r.offset(), (left ? std::to_string(*left) + " bytes" : std::string("data")) + " after " + after +
                           ": POINTS/WIDTH/HEIGHT in the header disagree with the file size");
  }
}

void read_binary(ByteReader& r, const PcdHeader& h, PointTable& t) {
  const std::size_t rec = h.point_size();
  check_fits(r, h.points, rec, "binary data");
  const auto cols = make_columns(h, static_cast<std::size_t>(h.points), t, r.source());
  if (rec == 0 || h.points == 0) {
    expect_end(r, "the header");
    return;
  }
  std::vector<std::size_t> off;
  std::vector<std::size_t> sz;
  std::size_t o = 0;
  for (const auto& f : h.fields) {
    for (std::size_t c = 0; c < f.count; ++c) {
      off.push_back(o);
      sz.push_back(scalar_size(f.type));
      o += scalar_size(f.type);
    }
  }
  std::vector<unsigned char*> base(cols.size(), nullptr);
  for (std::size_t j = 0; j < cols.size(); ++j) {
    if (cols[j]) base[j] = cols[j]->row_bytes(0);
  }
  constexpr bool swap = std::endian::native != std::endian::little;
  const std::size_t block = std::max<std::size_t>(1, kBlockBytes / rec);
  for (std::uint64_t done = 0; done < h.points;) {
    const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(block, h.points - done));
    const unsigned char* src = r.take(k * rec, "points " + std::to_string(done) + ".." + std::to_string(done + k - 1));
    for (std::size_t j = 0; j < cols.size(); ++j) {
      if (!base[j]) continue;
      unsigned char* dst = base[j] + done * sz[j];
      const unsigned char* s = src + off[j];
      for (std::size_t i = 0; i < k; ++i, dst += sz[j], s += rec) {
        std::memcpy(dst, s, sz[j]);
        if (swap) detail::byteswap_inplace(dst, sz[j]);
      }
    }
    done += k;
  }
  expect_end(r, "the last point");
}

void read_compressed(ByteReader& r, const PcdHeader& h, PointTable& t) {
  const std::uint64_t at = r.offset();
  const unsigned char* sizes = r.take(8, "binary_compressed sizes (compressed, uncompressed: uint32 each)");
  const std::uint32_t csize = detail::load_le<std::uint32_t>(sizes);
  const std::uint32_t usize = detail::load_le<std::uint32_t>(sizes + 4);
  const std::uint64_t rec = h.point_size();
  if (rec != 0 && h.points > std::numeric_limits<std::uint64_t>::max() / rec) r.fail(at, "POINTS × point size overflows");
  if (usize != h.points * rec) {
    r.fail(at + 4, "uncompressed size " + std::to_string(usize) + " disagrees with POINTS × point size = " +
                       std::to_string(h.points) + " × " + std::to_string(rec));
  }
  if (const auto left = r.remaining(); left && csize > *left) {
    r.fail(at, "compressed size " + std::to_string(csize) + " exceeds the " + std::to_string(*left) +
                   " bytes left: file truncated");
  }
  if (static_cast<std::uint64_t>(usize) > static_cast<std::uint64_t>(csize) * detail::kLzfMaxExpansion) {
    r.fail(at, "uncompressed size " + std::to_string(usize) + " is impossible for " + std::to_string(csize) +
                   " compressed LZF bytes");
  }
  const auto cols = make_columns(h, static_cast<std::size_t>(h.points), t, r.source());
  std::vector<unsigned char> comp(csize);
  const std::uint64_t data_at = r.offset();
  r.read(comp.data(), comp.size(), "LZF data");
  expect_end(r, "the compressed data");
  std::vector<unsigned char> raw;
  try {
    raw = detail::lzf_decompress(comp.data(), comp.size(), usize);
  } catch (const detail::LzfError& e) {
    r.fail(data_at + e.offset, std::string("corrupt LZF data: ") + e.what());
  }
  // Layout: field by field (structure of arrays), each points × size × count bytes.
  constexpr bool swap = std::endian::native != std::endian::little;
  std::size_t o = 0;
  std::size_t j = 0;
  const auto n = static_cast<std::size_t>(h.points);
  for (const auto& f : h.fields) {
    const std::size_t s = scalar_size(f.type);
    std::vector<unsigned char*> base(f.count, nullptr);
    for (std::size_t c = 0; c < f.count; ++c) {
      if (cols[j + c] && n) base[c] = cols[j + c]->row_bytes(0);
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c = 0; c < f.count; ++c) {
        if (base[c]) {
          unsigned char* dst = base[c] + i * s;
          std::memcpy(dst, raw.data() + o, s);
          if (swap) detail::byteswap_inplace(dst, s);
        }
        o += s;
      }
    }
    j += f.count;
  }
}

void read_ascii(ByteReader& r, const PcdHeader& h, std::size_t first_line, PointTable& t) {
  std::size_t values = 0;
  for (const auto& f : h.fields) values += f.count;
  check_fits(r, h.points, 2 * values - 1, "ascii data");  // a digit and a separator per value
  const auto cols = make_columns(h, static_cast<std::size_t>(h.points), t, r.source());
  std::vector<ScalarType> types;
  std::vector<std::string> names;
  for (const auto& f : h.fields) {
    for (std::size_t c = 0; c < f.count; ++c) {
      types.push_back(f.type);
      names.push_back(f.name);
    }
  }
  std::string line;
  std::size_t n = first_line - 1;
  std::vector<std::string> tok;
  for (std::uint64_t i = 0; i < h.points;) {
    if (!r.getline(line, detail::kMaxHeaderLine * 16, "PCD data line")) {
      throw InputError(r.source(), InputError::line(n + 1),
                       "unexpected end of file after " + std::to_string(i) + " of " + std::to_string(h.points) +
                           " points");
    }
    ++n;
    tok = split_ws(line);
    if (tok.empty()) continue;
    if (tok.size() != values) {
      throw InputError(r.source(), InputError::line(n),
                       "point " + std::to_string(i) + " has " + std::to_string(tok.size()) + " values, expected " +
                           std::to_string(values) + " (FIELDS × COUNT)");
    }
    for (std::size_t j = 0; j < values; ++j) {
      double v = 0;
      if (tok[j].size() > kMaxToken || !parse_ascii_scalar(tok[j], types[j], v)) {
        throw InputError(r.source(), InputError::line(n),
                         "field '" + names[j] + "': '" + tok[j].substr(0, 40) + "' is not a valid " +
                             pcd_type_char(types[j]) + std::to_string(scalar_size(types[j])));
      }
      if (cols[j]) cols[j]->set(static_cast<std::size_t>(i), v);
    }
    ++i;
  }
  while (r.getline(line, detail::kMaxHeaderLine * 16, "PCD data line")) {
    ++n;
    if (!split_ws(line).empty()) {
      throw InputError(r.source(), InputError::line(n),
                       "data after the last of " + std::to_string(h.points) + " points: POINTS is too small");
    }
  }
}

}  // namespace

PcdFile read_pcd(std::istream& in, const std::string& name) {
  ByteReader r(in, name);
  const ParsedHeader ph = parse_pcd_header(r);
  PcdFile f;
  f.header = ph.h;
  switch (ph.h.encoding) {
    case PcdEncoding::kAscii: read_ascii(r, ph.h, ph.lines + 1, f.table); break;
    case PcdEncoding::kBinary: read_binary(r, ph.h, f.table); break;
    case PcdEncoding::kBinaryCompressed: read_compressed(r, ph.h, f.table); break;
  }
  return f;
}

PcdFile read_pcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  return read_pcd(in, path);
}

void write_pcd(std::ostream& out, const PointTable& table, PcdEncoding encoding) {
  if (table.num_columns() == 0) throw std::invalid_argument("write_pcd: the table has no columns");
  const std::size_t n = table.rows();
  std::string h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const auto& c : table.columns()) {
    if (c.name().empty() || c.name().find_first_of(" \t\r\n") != std::string::npos) {
      throw std::invalid_argument("write_pcd: column name '" + c.name() + "' is empty or contains whitespace");
    }
    h += ' ';
    h += c.name();
  }
  h += "\nSIZE";
  for (const auto& c : table.columns()) {
    h += ' ';
    h += std::to_string(scalar_size(c.type()));
  }
  h += "\nTYPE";
  for (const auto& c : table.columns()) {
    h += ' ';
    h += pcd_type_char(c.type());
  }
  h += "\nCOUNT";
  for (std::size_t k = 0; k < table.num_columns(); ++k) h += " 1";
  h += "\nWIDTH " + std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA ";
  h += encoding == PcdEncoding::kAscii ? "ascii\n" : encoding == PcdEncoding::kBinary ? "binary\n" : "binary_compressed\n";
  out.write(h.data(), static_cast<std::streamsize>(h.size()));

  std::size_t rec = 0;
  for (const auto& c : table.columns()) rec += scalar_size(c.type());
  constexpr bool swap = std::endian::native != std::endian::little;
  if (encoding == PcdEncoding::kAscii) {
    std::string buf;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < table.num_columns(); ++k) {
        const Column& c = table.columns()[k];
        if (k) buf += ' ';
        if (c.type() == ScalarType::kFloat32) {
          buf += detail::format_float(c.values<float>()[i]);
        } else if (c.type() == ScalarType::kFloat64) {
          buf += detail::format_double(c.values<double>()[i]);
        } else if (c.type() == ScalarType::kUInt64) {
          buf += std::to_string(c.values<std::uint64_t>()[i]);
        } else if (c.type() == ScalarType::kInt64) {
          buf += std::to_string(c.values<std::int64_t>()[i]);
        } else {
          buf += std::to_string(static_cast<long long>(c.get(i)));
        }
      }
      buf += '\n';
      if (buf.size() >= kBlockBytes) {
        out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
        buf.clear();
      }
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    return;
  }
  if (encoding == PcdEncoding::kBinary) {
    std::vector<unsigned char> buf;
    buf.reserve(std::min(kBlockBytes + rec, n * rec));
    for (std::size_t i = 0; i < n; ++i) {
      for (const auto& c : table.columns()) {
        const std::size_t s = scalar_size(c.type());
        const unsigned char* p = c.row_bytes(i);
        const std::size_t at = buf.size();
        buf.insert(buf.end(), p, p + s);
        if (swap) detail::byteswap_inplace(buf.data() + at, s);
      }
      if (buf.size() >= kBlockBytes) {
        out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
        buf.clear();
      }
    }
    out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
    return;
  }
  // binary_compressed: field-major raw data, LZF-compressed, preceded by both sizes.
  if (n * rec > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("write_pcd: binary_compressed holds at most 4 GiB of point data");
  }
  std::vector<unsigned char> raw;
  raw.reserve(n * rec);
  for (const auto& c : table.columns()) {
    const std::size_t s = scalar_size(c.type());
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned char* p = c.row_bytes(i);
      const std::size_t at = raw.size();
      raw.insert(raw.end(), p, p + s);
      if (swap) detail::byteswap_inplace(raw.data() + at, s);
    }
  }
  const auto comp = detail::lzf_compress(raw.data(), raw.size());
  unsigned char sizes[8];
  detail::store_le<std::uint32_t>(sizes, static_cast<std::uint32_t>(comp.size()));
  detail::store_le<std::uint32_t>(sizes + 4, static_cast<std::uint32_t>(raw.size()));
  out.write(reinterpret_cast<const char*>(sizes), 8);
  out.write(reinterpret_cast<const char*>(comp.data()), static_cast<std::streamsize>(comp.size()));
}

void write_pcd(const std::string& path, const PointTable& table, PcdEncoding encoding) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open the file for writing");
  write_pcd(out, table, encoding);
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
}

sensors::PointCloud pcd_to_cloud(const PcdFile& file, const std::string& name, const CloudFieldConfig& config,
                                 CloudConversionStats* stats) {
  return table_to_cloud(file.table, name, config, stats);
}

sensors::PointCloud read_pcd_cloud(const std::string& path, const CloudFieldConfig& config,
                                   CloudConversionStats* stats) {
  return pcd_to_cloud(read_pcd(path), path, config, stats);
}

}  // namespace georeg::io
