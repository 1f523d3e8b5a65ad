#include "georeg/io/ply.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/io/pointfile_binary.h"
#include "georeg/io/pointfile_cloud.h"

namespace georeg::io {

const PlyElement* PlyFile::find(const std::string& element) const {
  for (const auto& e : elements) {
    if (e.name == element) return &e;
  }
  return nullptr;
}
PlyElement* PlyFile::find(const std::string& element) {
  for (auto& e : elements) {
    if (e.name == element) return &e;
  }
  return nullptr;
}

namespace {

using detail::ByteReader;

using detail::kBlockBytes;
using detail::kMaxToken;
using detail::parse_ascii_scalar;
using detail::split_ws;

// ---------------------------------------------------------------- header
struct PropertyDecl {
  std::string name;
  bool is_list = false;
  ScalarType type = ScalarType::kFloat32;  // scalar type, or item type of a list
  ScalarType count_type = ScalarType::kUInt8;
};

struct ElementDecl {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PropertyDecl> properties;
  std::size_t header_line = 0;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<std::string> comments, obj_info;
  std::vector<ElementDecl> elements;
  std::size_t lines = 0;  // header lines, including end_header
};

/// Text after the first word (comments keep their inner spacing).
std::string rest_after_keyword(const std::string& line) {
  std::size_t p = line.find_first_of(" \t");
  if (p == std::string::npos) return {};
  p = line.find_first_not_of(" \t", p);
  return p == std::string::npos ? std::string{} : line.substr(p);
}

constexpr const char* kTypeList = "char, uchar, short, ushort, int, uint, float, double (or int8 … float64)";

PlyHeader parse_ply_header(ByteReader& r) {
  const std::string& src = r.source();
  PlyHeader h;
  std::string line;
  std::size_t n = 0;
  auto err = [&](const std::string& msg) -> InputError { return InputError(src, InputError::line(n), msg); };

  if (!r.getline(line, detail::kMaxHeaderLine, "PLY header line") || (++n, line != "ply")) {
    n = 1;
    throw err("expected the magic 'ply' on the first line");
  }
  bool have_format = false;
  bool ended = false;
  while (r.getline(line, detail::kMaxHeaderLine, "PLY header line")) {
    ++n;
    const auto w = split_ws(line);
    if (w.empty()) continue;
    const std::string& key = w[0];
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "comment") {
      h.comments.push_back(rest_after_keyword(line));
    } else if (key == "obj_info") {
      h.obj_info.push_back(rest_after_keyword(line));
    } else if (key == "format") {
      if (have_format) throw err("second 'format' line");
      if (w.size() != 3) throw err("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      if (w[1] == "ascii") {
        h.format = PlyFormat::kAscii;
      } else if (w[1] == "binary_little_endian") {
        h.format = PlyFormat::kBinaryLittleEndian;
      } else if (w[1] == "binary_big_endian") {
        h.format = PlyFormat::kBinaryBigEndian;
      } else {
        throw err("unknown format '" + w[1] + "', expected ascii, binary_little_endian or binary_big_endian");
      }
      if (w[2] != "1.0") throw err("unsupported PLY version '" + w[2] + "', expected 1.0");
      have_format = true;
    } else if (key == "element") {
      if (w.size() != 3) throw err("expected 'element <name> <count>'");
      ElementDecl e;
      e.name = w[1];
      e.header_line = n;
      const auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec != std::errc() || p != w[2].data() + w[2].size()) {
        throw err("element '" + e.name + "': count '" + w[2] + "' is not a non-negative integer");
      }
      for (const auto& o : h.elements) {
        if (o.name == e.name) throw err("duplicate element '" + e.name + "'");
      }
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) throw err("'property' before any 'element'");
      ElementDecl& e = h.elements.back();
      PropertyDecl p;
      if (w.size() >= 2 && w[1] == "list") {
        if (w.size() != 5) throw err("expected 'property list <count type> <item type> <name>'");
        const auto ct = parse_ply_scalar(w[2]);
        const auto it = parse_ply_scalar(w[3]);
        if (!ct) throw err("unknown list count type '" + w[2] + "', expected " + kTypeList);
        if (!it) throw err("unknown list item type '" + w[3] + "', expected " + kTypeList);
        if (is_float(*ct)) throw err("list count type '" + w[2] + "' must be an integer type");
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = w[4];
      } else {
        if (w.size() != 3) throw err("expected 'property <type> <name>'");
        const auto t = parse_ply_scalar(w[1]);
        if (!t) throw err("unknown property type '" + w[1] + "', expected " + kTypeList);
        p.type = *t;
        p.name = w[2];
      }
      for (const auto& o : e.properties) {
        if (o.name == p.name) throw err("duplicate property '" + p.name + "' in element '" + e.name + "'");
      }
      e.properties.push_back(std::move(p));
    } else {
      throw err("unknown header keyword '" + key +
                "', expected format, element, property, comment, obj_info or end_header");
    }
  }
  if (!ended) {
    ++n;
    throw err("unexpected end of file in the header: expected 'end_header'");
  }
  if (!have_format) throw err("header has no 'format' line");
  h.lines = n;
  return h;
}

// ---------------------------------------------------------------- body
struct Target {  // where a property's values go
  Column* column = nullptr;
  unsigned char* base = nullptr;  // column storage, row 0
  PlyListProperty* list = nullptr;
};

void setup_element(const ElementDecl& d, bool keep, std::size_t rows, PlyElement& out, std::vector<Target>& targets) {
  targets.assign(d.properties.size(), {});
  if (!keep) return;
  out.name = d.name;
  out.count = static_cast<std::size_t>(d.count);
  for (const auto& p : d.properties) {
    out.property_order.push_back(p.name);
    if (p.is_list) {
      PlyListProperty l;
      l.name = p.name;
      l.count_type = p.count_type;
      l.item_type = p.type;
      l.offsets.reserve(rows + 1);
      out.lists.push_back(std::move(l));
    } else {
      out.scalars.add(Column(p.name, p.type, rows));
    }
  }
  std::size_t si = 0, li = 0;
  for (std::size_t k = 0; k < d.properties.size(); ++k) {
    if (d.properties[k].is_list) {
      targets[k].list = &out.lists[li++];
    } else {
      targets[k].column = &out.scalars.columns()[si++];
      targets[k].base = rows ? targets[k].column->row_bytes(0) : nullptr;
    }
  }
}

/// Validates `count` rows of at least `min_row` bytes against the bytes left.
void check_fits(ByteReader& r, const ElementDecl& d, std::uint64_t min_row) {
  const auto left = r.remaining();
  if (!left || min_row == 0) return;
  if (d.count > *left / min_row) {
    r.fail(r.offset(), "element '" + d.name + "' (header line " + std::to_string(d.header_line) + ") declares " +
                           std::to_string(d.count) + " rows of at least " + std::to_string(min_row) +
                           " bytes, but only " + std::to_string(*left) +
                           " bytes are left: file truncated or count wrong");
  }
}

void read_binary_element(ByteReader& r, const ElementDecl& d, bool keep, bool little, PlyElement& out) {
  std::uint64_t min_row = 0;
  bool has_list = false;
  for (const auto& p : d.properties) {
    min_row += scalar_size(p.is_list ? p.count_type : p.type);
    has_list |= p.is_list;
  }
  check_fits(r, d, min_row);
  const bool known = r.remaining().has_value();
  std::vector<Target> targets;
  // Pre-size only when the file size vouches for the count (else grow as read).
  setup_element(d, keep, known ? static_cast<std::size_t>(d.count) : 0, out, targets);
  const bool swap = little != (std::endian::native == std::endian::little);

  if (!has_list) {
    if (!keep) {
      r.skip(d.count * min_row, "element '" + d.name + "'");
      return;
    }
    if (d.count == 0) return;
    if (min_row == 0) return;  // rows without properties carry no bytes
    std::vector<std::size_t> offs, sizes;
    std::size_t o = 0;
    for (const auto& p : d.properties) {
      offs.push_back(o);
      sizes.push_back(scalar_size(p.type));
      o += scalar_size(p.type);
    }
    const std::size_t row = o;
    const std::size_t block = std::max<std::size_t>(1, kBlockBytes / row);
    for (std::uint64_t done = 0; done < d.count;) {
      const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(block, d.count - done));
      const unsigned char* src = r.take(k * row, "element '" + d.name + "' rows " + std::to_string(done) + ".." +
                                                     std::to_string(done + k - 1));
      if (!known) {
        for (std::size_t j = 0; j < targets.size(); ++j) {
          targets[j].column->resize(static_cast<std::size_t>(done + k));
          targets[j].base = targets[j].column->row_bytes(0);
        }
      }
      for (std::size_t j = 0; j < targets.size(); ++j) {
        const std::size_t sz = sizes[j];
        unsigned char* dst = targets[j].base + done * sz;
        const unsigned char* s = src + offs[j];
        for (std::size_t i = 0; i < k; ++i, dst += sz, s += row) {
          std::memcpy(dst, s, sz);
          if (swap) detail::byteswap_inplace(dst, sz);
        }
      }
      done += k;
    }
    return;
  }

  // Rows with list properties: variable size, decoded value by value.
  for (std::uint64_t i = 0; i < d.count; ++i) {
    for (std::size_t j = 0; j < d.properties.size(); ++j) {
      const PropertyDecl& p = d.properties[j];
      if (!p.is_list) {
        const unsigned char* s = r.take(scalar_size(p.type), "property '" + p.name + "'");
        if (keep) {
          const std::size_t sz = scalar_size(p.type);
          if (!known) {
            targets[j].column->resize(static_cast<std::size_t>(i + 1));
            targets[j].base = targets[j].column->row_bytes(0);
          }
          unsigned char* dst = targets[j].base + i * sz;
          std::memcpy(dst, s, sz);
          if (swap) detail::byteswap_inplace(dst, sz);
        }
        continue;
      }
      const std::uint64_t at = r.offset();
      const double c = detail::load_scalar(r.take(scalar_size(p.count_type), "list count of '" + p.name + "'"),
                                           p.count_type, little);
      if (c < 0) r.fail(at, "list '" + p.name + "' has a negative count " + std::to_string(c));
      const auto cnt = static_cast<std::uint64_t>(c);
      const std::size_t isz = scalar_size(p.type);
      if (const auto left = r.remaining(); left && cnt > *left / isz) {
        r.fail(at, "list '" + p.name + "' of element '" + d.name + "' row " + std::to_string(i) + " declares " +
                       std::to_string(cnt) + " items, only " + std::to_string(*left) + " bytes are left");
      }
      if (!keep) {
        r.skip(cnt * isz, "items of list '" + p.name + "'");
        continue;
      }
      PlyListProperty& l = *targets[j].list;
      for (std::uint64_t q = 0; q < cnt; ++q) {
        l.items.push_back(detail::load_scalar(r.take(isz, "item of list '" + p.name + "'"), p.type, little));
      }
      l.offsets.push_back(l.items.size());
    }
  }
}

void read_ascii_element(ByteReader& r, const ElementDecl& d, bool keep, std::size_t& line, PlyElement& out) {
  if (d.properties.empty()) {  // rows without properties carry no text
    std::vector<Target> none;
    setup_element(d, keep, 0, out, none);
    return;
  }
  // Each value takes at least 2 bytes (a digit and a separator), bar the last.
  check_fits(r, d, 2 * std::max<std::uint64_t>(1, d.properties.size()) - 1);
  const bool known = r.remaining().has_value();
  std::vector<Target> targets;
  setup_element(d, keep, known ? static_cast<std::size_t>(d.count) : 0, out, targets);
  std::string tok;
  auto next = [&](const PropertyDecl& p, ScalarType t, std::uint64_t row) {
    if (!r.next_token(tok, kMaxToken, line)) {
      throw InputError(r.source(), InputError::line(line),
                       "unexpected end of file: element '" + d.name + "' row " + std::to_string(row) + " of " +
                           std::to_string(d.count) + " (header line " + std::to_string(d.header_line) +
                           "), expected a value for '" + p.name + "'");
    }
    double v = 0;
    if (!parse_ascii_scalar(tok, t, v)) {
      throw InputError(r.source(), InputError::line(line),
                       "element '" + d.name + "' property '" + p.name + "': '" + tok + "' is not a valid " +
                           scalar_ply_name(t));
    }
    return v;
  };
  for (std::uint64_t i = 0; i < d.count; ++i) {
    for (std::size_t j = 0; j < d.properties.size(); ++j) {
      const PropertyDecl& p = d.properties[j];
      if (!p.is_list) {
        const double v = next(p, p.type, i);
        if (keep) {
          if (known) {
            targets[j].column->set(static_cast<std::size_t>(i), v);
          } else {
            targets[j].column->push_back(v);
          }
        }
        continue;
      }
      const double c = next(p, p.count_type, i);
      if (c < 0) {
        throw InputError(r.source(), InputError::line(line), "list '" + p.name + "' has a negative count");
      }
      const auto cnt = static_cast<std::uint64_t>(c);
      if (const auto left = r.remaining(); left && cnt > *left / 2 + 1) {
        throw InputError(r.source(), InputError::line(line),
                         "list '" + p.name + "' declares " + std::to_string(cnt) + " items, only " +
                             std::to_string(*left) + " bytes are left");
      }
      for (std::uint64_t q = 0; q < cnt; ++q) {
        const double v = next(p, p.type, i);
        if (keep) targets[j].list->items.push_back(v);
      }
      if (keep) targets[j].list->offsets.push_back(targets[j].list->items.size());
    }
  }
}

bool wanted(const PlyReadOptions& o, const std::string& element) {
  return o.elements.empty() || std::find(o.elements.begin(), o.elements.end(), element) != o.elements.end();
}

}  // namespace

PlyFile read_ply(std::istream& in, const std::string& name, const PlyReadOptions& options) {
  ByteReader r(in, name);
  const PlyHeader h = parse_ply_header(r);
  PlyFile f;
  f.format = h.format;
  f.comments = h.comments;
  f.obj_info = h.obj_info;
  std::size_t line = h.lines + 1;
  for (const ElementDecl& d : h.elements) {
    const bool keep = wanted(options, d.name);
    PlyElement e;
    if (h.format == PlyFormat::kAscii) {
      read_ascii_element(r, d, keep, line, e);
    } else {
      read_binary_element(r, d, keep, h.format == PlyFormat::kBinaryLittleEndian, e);
    }
    if (keep) f.elements.push_back(std::move(e));
  }
  // Anything after the last element means the counts disagree with the file.
  if (h.format == PlyFormat::kAscii) {
    std::string tok;
    if (r.next_token(tok, kMaxToken, line)) {
      throw InputError(name, InputError::line(line),
                       "data after the last element ('" + tok + "'): element counts in the header are too small");
    }
  } else if (!r.at_end()) {
    const std::uint64_t at = r.offset();
    const auto left = r.remaining();
    r.fail(at, (left ? std::to_string(*left) + " bytes" : std::string("data")) +
                   " after the last element: element counts in the header are too small");
  }
  return f;
}

PlyFile read_ply(const std::string& path, const PlyReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  return read_ply(in, path, options);
}

// ---------------------------------------------------------------- writing
namespace {

void check_name(const std::string& what, const std::string& n) {
  if (n.empty() || n.find_first_of(" \t\r\n") != std::string::npos) {
    throw std::invalid_argument("PLY " + what + " name '" + n + "' is empty or contains whitespace");
  }
}

struct WriteProp {
  const Column* column = nullptr;
  const PlyListProperty* list = nullptr;
};

std::vector<WriteProp> write_order(const PlyElement& e) {
  for (const auto& c : e.scalars.columns()) {
    check_name("property", c.name());
    if (c.size() != e.count) {
      throw std::invalid_argument("PLY element '" + e.name + "': column '" + c.name() + "' has " +
                                  std::to_string(c.size()) + " rows, count is " + std::to_string(e.count));
    }
    if (c.type() == ScalarType::kInt64 || c.type() == ScalarType::kUInt64) {
      throw std::invalid_argument("PLY has no 64-bit integer type: column '" + c.name() + "' of element '" + e.name +
                                  "' must be converted first");
    }
  }
  for (const auto& l : e.lists) {
    check_name("property", l.name);
    if (l.offsets.size() != e.count + 1 || l.offsets.front() != 0 || l.offsets.back() != l.items.size() ||
        !std::is_sorted(l.offsets.begin(), l.offsets.end())) {
      throw std::invalid_argument("PLY element '" + e.name + "': list '" + l.name +
                                  "' offsets must be count + 1 ascending values from 0 to items.size()");
    }
    if (is_float(l.count_type) || l.count_type == ScalarType::kInt64 || l.count_type == ScalarType::kUInt64 ||
        l.item_type == ScalarType::kInt64 || l.item_type == ScalarType::kUInt64) {
      throw std::invalid_argument("PLY list '" + l.name + "': count type must be an integer type of PLY, items too");
    }
  }
  std::vector<WriteProp> order;
  if (e.property_order.empty()) {
    for (const auto& c : e.scalars.columns()) order.push_back({&c, nullptr});
    for (const auto& l : e.lists) order.push_back({nullptr, &l});
    return order;
  }
  std::set<std::string> seen;
  for (const auto& n : e.property_order) {
    if (!seen.insert(n).second) throw std::invalid_argument("PLY property '" + n + "' listed twice");
    WriteProp w;
    w.column = e.scalars.find(n);
    for (const auto& l : e.lists) {
      if (l.name == n) w.list = &l;
    }
    if (!w.column && !w.list) throw std::invalid_argument("PLY property_order names unknown property '" + n + "'");
    if (w.column && w.list) throw std::invalid_argument("PLY property '" + n + "' is both scalar and list");
    order.push_back(w);
  }
  if (order.size() != e.scalars.num_columns() + e.lists.size()) {
    throw std::invalid_argument("PLY element '" + e.name + "': property_order does not list every property");
  }
  return order;
}

/// Integer text of an integral double (exact: PLY integers are at most 32 bit).
std::string format_integer(double v) { return std::to_string(static_cast<long long>(v)); }

std::string ascii_value(double v, ScalarType t) {
  if (t == ScalarType::kFloat32) return detail::format_float(static_cast<float>(v));
  if (t == ScalarType::kFloat64) return detail::format_double(v);
  unsigned char b[8];
  detail::store_scalar(b, t, v, std::endian::native == std::endian::little);
  return format_integer(detail::load_scalar(b, t, std::endian::native == std::endian::little));
}

std::string ascii_column_value(const Column& c, std::size_t i) {
  switch (c.type()) {
    case ScalarType::kFloat32: return detail::format_float(c.values<float>()[i]);
    case ScalarType::kFloat64: return detail::format_double(c.values<double>()[i]);
    default: return format_integer(c.get(i));
  }
}

}  // namespace

void write_ply(std::ostream& out, const PlyFile& file) {
  std::vector<std::vector<WriteProp>> orders;
  for (const auto& e : file.elements) {
    check_name("element", e.name);
    orders.push_back(write_order(e));
  }
  std::string h = "ply\nformat ";
  h += file.format == PlyFormat::kAscii                ? "ascii"
       : file.format == PlyFormat::kBinaryLittleEndian ? "binary_little_endian"
                                                       : "binary_big_endian";
  h += " 1.0\n";
  for (const auto& c : file.comments) {
    if (c.find_first_of("\r\n") != std::string::npos) throw std::invalid_argument("PLY comment contains a line break");
    h += "comment " + c + "\n";
  }
  for (const auto& c : file.obj_info) {
    if (c.find_first_of("\r\n") != std::string::npos) throw std::invalid_argument("PLY obj_info contains a line break");
    h += "obj_info " + c + "\n";
  }
  for (std::size_t k = 0; k < file.elements.size(); ++k) {
    const auto& e = file.elements[k];
    h += "element " + e.name + " " + std::to_string(e.count) + "\n";
    for (const auto& w : orders[k]) {
      if (w.column) {
        h += std::string("property ") + scalar_ply_name(w.column->type()) + " " + w.column->name() + "\n";
      } else {
        h += std::string("property list ") + scalar_ply_name(w.list->count_type) + " " +
             scalar_ply_name(w.list->item_type) + " " + w.list->name + "\n";
      }
    }
  }
  h += "end_header\n";
  out.write(h.data(), static_cast<std::streamsize>(h.size()));

  const bool little = file.format == PlyFormat::kBinaryLittleEndian;
  const bool swap = little != (std::endian::native == std::endian::little);
  std::string buf;
  auto flush = [&](bool force) {
    if (force || buf.size() >= kBlockBytes) {
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    }
  };
  for (std::size_t k = 0; k < file.elements.size(); ++k) {
    const auto& e = file.elements[k];
    const auto& order = orders[k];
    if (order.empty()) continue;  // rows without properties carry no bytes (nor text)
    std::vector<const unsigned char*> base(order.size(), nullptr);
    for (std::size_t j = 0; j < order.size(); ++j) {
      if (order[j].column && e.count) base[j] = order[j].column->row_bytes(0);
    }
    for (std::size_t i = 0; i < e.count; ++i) {
      for (std::size_t j = 0; j < order.size(); ++j) {
        const WriteProp& w = order[j];
        if (file.format == PlyFormat::kAscii) {
          if (j) buf += ' ';
          if (w.column) {
            buf += ascii_column_value(*w.column, i);
          } else {
            const std::size_t b = w.list->offsets[i], n = w.list->offsets[i + 1] - b;
            buf += ascii_value(static_cast<double>(n), w.list->count_type);
            for (std::size_t q = 0; q < n; ++q) {
              buf += ' ';
              buf += ascii_value(w.list->items[b + q], w.list->item_type);
            }
          }
          continue;
        }
        unsigned char tmp[8];
        if (w.column) {
          const std::size_t sz = scalar_size(w.column->type());
          std::memcpy(tmp, base[j] + i * sz, sz);
          if (swap) detail::byteswap_inplace(tmp, sz);
          buf.append(reinterpret_cast<const char*>(tmp), sz);
        } else {
          const std::size_t b = w.list->offsets[i], n = w.list->offsets[i + 1] - b;
          detail::store_scalar(tmp, w.list->count_type, static_cast<double>(n), little);
          buf.append(reinterpret_cast<const char*>(tmp), scalar_size(w.list->count_type));
          for (std::size_t q = 0; q < n; ++q) {
            detail::store_scalar(tmp, w.list->item_type, w.list->items[b + q], little);
            buf.append(reinterpret_cast<const char*>(tmp), scalar_size(w.list->item_type));
          }
        }
      }
      if (file.format == PlyFormat::kAscii) buf += '\n';
      flush(false);
    }
  }
  flush(true);
}

void write_ply(const std::string& path, const PlyFile& file) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open the file for writing");
  write_ply(out, file);
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
}

// ---------------------------------------------------------------- scans
PlyFile scan_to_ply(const sensors::PointCloud& cloud) {
  cloud.check_consistent();
  const std::size_t n = cloud.size();
  PlyElement v;
  v.name = "vertex";
  v.count = n;
  std::vector<float> x(n), y(n), z(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = cloud.xyz[i].x();
    y[i] = cloud.xyz[i].y();
    z[i] = cloud.xyz[i].z();
  }
  v.scalars.add(Column("x", std::move(x)));
  v.scalars.add(Column("y", std::move(y)));
  v.scalars.add(Column("z", std::move(z)));
  if (cloud.has_time()) v.scalars.add(Column("t", cloud.time_s));
  if (cloud.has_ring()) v.scalars.add(Column("ring", cloud.ring));
  if (cloud.has_label()) v.scalars.add(Column("label", cloud.label));
  if (cloud.has_intensity()) v.scalars.add(Column("intensity", cloud.intensity));
  PlyFile f;
  f.format = PlyFormat::kBinaryLittleEndian;
  f.comments.push_back("georeg scan: x y z [m] lidar frame, t [s] since scan start, ring, label (DESIGN.md 5)");
  f.elements.push_back(std::move(v));
  return f;
}

sensors::PointCloud ply_to_cloud(const PlyFile& file, const std::string& name) {
  const PlyElement* v = file.find("vertex");
  if (!v) throw InputError(name, InputError::field("vertex"), "no element 'vertex': expected the points there");
  return table_to_cloud(v->scalars, name);
}

sensors::PointCloud read_scan_ply(std::istream& in, const std::string& name) {
  PlyReadOptions o;
  o.elements = {"vertex"};
  return ply_to_cloud(read_ply(in, name, o), name);
}

sensors::PointCloud read_scan_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  return read_scan_ply(in, path);
}

void write_scan_ply(std::ostream& out, const sensors::PointCloud& cloud) { write_ply(out, scan_to_ply(cloud)); }

void write_scan_ply(const std::string& path, const sensors::PointCloud& cloud) { write_ply(path, scan_to_ply(cloud)); }

// ---------------------------------------------------------------- maps
void write_map_ply(const std::string& path, const sensors::PointCloud& cloud, const MapPlyInfo& info) {
  cloud.check_consistent();
  if (!info.origin.allFinite()) throw std::invalid_argument("write_map_ply: origin is not finite");
  const std::size_t n = cloud.size();
  PlyElement v;
  v.name = "vertex";
  v.count = n;
  std::vector<double> x(n), y(n), z(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = info.origin + cloud.xyz[i].cast<double>();
    x[i] = p.x();
    y[i] = p.y();
    z[i] = p.z();
  }
  v.scalars.add(Column("x", std::move(x)));
  v.scalars.add(Column("y", std::move(y)));
  v.scalars.add(Column("z", std::move(z)));
  v.scalars.add(cloud.has_label() ? Column("label", cloud.label) : Column("label", std::vector<std::uint8_t>(n, 0)));
  if (cloud.has_intensity()) v.scalars.add(Column("intensity", cloud.intensity));
  if (cloud.has_time()) v.scalars.add(Column("t", cloud.time_s));
  if (cloud.has_ring()) v.scalars.add(Column("ring", cloud.ring));
  PlyFile f;
  f.format = PlyFormat::kBinaryLittleEndian;
  f.comments.push_back("georeg map: x y z in the world CRS [m]");
  if (!info.crs.empty()) {
    if (info.crs.find_first_of("\r\n") != std::string::npos) throw std::invalid_argument("CRS contains a line break");
    f.comments.push_back("crs " + info.crs);
  }
  f.comments.push_back("origin " + detail::format_double(info.origin.x()) + " " + detail::format_double(info.origin.y()) +
                       " " + detail::format_double(info.origin.z()));
  f.elements.push_back(std::move(v));
  write_ply(path, f);
}

sensors::PointCloud read_map_ply(const std::string& path, const Eigen::Vector3d& origin, MapPlyInfo* info_out) {
  PlyReadOptions o;
  o.elements = {"vertex"};
  PlyFile f = read_ply(path, o);
  PlyElement* v = f.find("vertex");
  if (!v) throw InputError(path, InputError::field("vertex"), "no element 'vertex': expected the points there");
  if (info_out) {
    *info_out = MapPlyInfo{};
    for (const auto& c : f.comments) {
      const auto w = split_ws(c);
      if (w.size() == 2 && w[0] == "crs") info_out->crs = w[1];
      if (w.size() == 4 && w[0] == "origin") {
        for (int k = 0; k < 3; ++k) {
          double d = 0;
          if (!parse_ascii_scalar(w[k + 1], ScalarType::kFloat64, d)) {
            throw InputError(path, "comment 'origin'", "'" + w[k + 1] + "' is not a number");
          }
          info_out->origin[k] = d;
        }
      }
    }
  }
  // World → map in double, then the float conversion in table_to_cloud.
  PointTable& t = v->scalars;
  for (int k = 0; k < 3; ++k) {
    const char* axis = k == 0 ? "x" : k == 1 ? "y" : "z";
    Column* c = t.find(axis);
    if (!c) throw InputError(path, InputError::field(axis), std::string("missing coordinate column '") + axis + "'");
    std::vector<double> local = c->to_double();
    for (double& d : local) d -= origin[k];
    *c = Column(axis, std::move(local));
  }
  return table_to_cloud(t, path);
}

}  // namespace georeg::io
