#include "georeg/io/pointfile_table.h"

#include "georeg/io/pointfile_binary.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace georeg::io {

std::size_t scalar_size(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8:
    case ScalarType::kUInt8: return 1;
    case ScalarType::kInt16:
    case ScalarType::kUInt16: return 2;
    case ScalarType::kInt32:
    case ScalarType::kUInt32:
    case ScalarType::kFloat32: return 4;
    case ScalarType::kInt64:
    case ScalarType::kUInt64:
    case ScalarType::kFloat64: return 8;
  }
  return 0;
}

const char* scalar_ply_name(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8: return "char";
    case ScalarType::kUInt8: return "uchar";
    case ScalarType::kInt16: return "short";
    case ScalarType::kUInt16: return "ushort";
    case ScalarType::kInt32: return "int";
    case ScalarType::kUInt32: return "uint";
    case ScalarType::kInt64: return "int64";
    case ScalarType::kUInt64: return "uint64";
    case ScalarType::kFloat32: return "float";
    case ScalarType::kFloat64: return "double";
  }
  return "invalid";
}

std::optional<ScalarType> parse_ply_scalar(const std::string& n) {
  if (n == "char" || n == "int8") return ScalarType::kInt8;
  if (n == "uchar" || n == "uint8") return ScalarType::kUInt8;
  if (n == "short" || n == "int16") return ScalarType::kInt16;
  if (n == "ushort" || n == "uint16") return ScalarType::kUInt16;
  if (n == "int" || n == "int32") return ScalarType::kInt32;
  if (n == "uint" || n == "uint32") return ScalarType::kUInt32;
  if (n == "float" || n == "float32") return ScalarType::kFloat32;
  if (n == "double" || n == "float64") return ScalarType::kFloat64;
  return std::nullopt;
}

bool is_float(ScalarType t) { return t == ScalarType::kFloat32 || t == ScalarType::kFloat64; }
bool is_signed(ScalarType t) {
  return t == ScalarType::kInt8 || t == ScalarType::kInt16 || t == ScalarType::kInt32 || t == ScalarType::kInt64 ||
         is_float(t);
}

namespace {

Column::Data make_data(ScalarType t, std::size_t rows) {
  switch (t) {
    case ScalarType::kInt8: return std::vector<std::int8_t>(rows);
    case ScalarType::kUInt8: return std::vector<std::uint8_t>(rows);
    case ScalarType::kInt16: return std::vector<std::int16_t>(rows);
    case ScalarType::kUInt16: return std::vector<std::uint16_t>(rows);
    case ScalarType::kInt32: return std::vector<std::int32_t>(rows);
    case ScalarType::kUInt32: return std::vector<std::uint32_t>(rows);
    case ScalarType::kInt64: return std::vector<std::int64_t>(rows);
    case ScalarType::kUInt64: return std::vector<std::uint64_t>(rows);
    case ScalarType::kFloat32: return std::vector<float>(rows);
    case ScalarType::kFloat64: return std::vector<double>(rows);
  }
  throw std::invalid_argument("invalid scalar type");
}

/// double → T: floats by cast, integers rounded and clamped (NaN → 0).
template <class T>
T convert(double v) {
  if constexpr (std::is_floating_point_v<T>) {
    constexpr double max = static_cast<double>(std::numeric_limits<T>::max());
    if (v > max) return std::numeric_limits<T>::infinity();
    if (v < -max) return -std::numeric_limits<T>::infinity();
    return static_cast<T>(v);
  } else {
    if (std::isnan(v)) return T{0};
    const double r = std::round(v);
    constexpr double lo = static_cast<double>(std::numeric_limits<T>::lowest());
    // The largest double not above max (2^63 - 1 and 2^64 - 1 are not representable).
    const double hi = std::nextafter(static_cast<double>(std::numeric_limits<T>::max()), 0.0);
    if (r <= lo) return std::numeric_limits<T>::lowest();
    if (r >= hi) return sizeof(T) >= 8 ? static_cast<T>(hi) : std::numeric_limits<T>::max();
    return static_cast<T>(r);
  }
}

}  // namespace

namespace detail {
void store_scalar(unsigned char* p, ScalarType t, double v, bool little_endian) {
  auto put = [&]<class T>(T) {
    const T x = convert<T>(v);
    std::memcpy(p, &x, sizeof(T));
  };
  switch (t) {
    case ScalarType::kInt8: put(std::int8_t{}); break;
    case ScalarType::kUInt8: put(std::uint8_t{}); break;
    case ScalarType::kInt16: put(std::int16_t{}); break;
    case ScalarType::kUInt16: put(std::uint16_t{}); break;
    case ScalarType::kInt32: put(std::int32_t{}); break;
    case ScalarType::kUInt32: put(std::uint32_t{}); break;
    case ScalarType::kInt64: put(std::int64_t{}); break;
    case ScalarType::kUInt64: put(std::uint64_t{}); break;
    case ScalarType::kFloat32: put(float{}); break;
    case ScalarType::kFloat64: put(double{}); break;
  }
  if (little_endian != (std::endian::native == std::endian::little)) byteswap_inplace(p, scalar_size(t));
}
}  // namespace detail

Column::Column(std::string name, ScalarType type, std::size_t rows) : name_(std::move(name)), data_(make_data(type, rows)) {}

std::size_t Column::size() const {
  return std::visit([](const auto& v) { return v.size(); }, data_);
}
void Column::resize(std::size_t rows) {
  std::visit([rows](auto& v) { v.resize(rows); }, data_);
}
void Column::reserve(std::size_t rows) {
  std::visit([rows](auto& v) { v.reserve(rows); }, data_);
}
double Column::get(std::size_t i) const {
  return std::visit([i](const auto& v) { return static_cast<double>(v.at(i)); }, data_);
}
void Column::set(std::size_t i, double x) {
  std::visit(
      [i, x](auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        v.at(i) = convert<T>(x);
      },
      data_);
}
void Column::push_back(double x) {
  std::visit(
      [x](auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        v.push_back(convert<T>(x));
      },
      data_);
}
std::vector<double> Column::to_double() const {
  return std::visit([](const auto& v) { return std::vector<double>(v.begin(), v.end()); }, data_);
}
const unsigned char* Column::row_bytes(std::size_t i) const {
  return std::visit(
      [i](const auto& v) { return reinterpret_cast<const unsigned char*>(v.data() + i); }, data_);
}
unsigned char* Column::row_bytes(std::size_t i) {
  return std::visit([i](auto& v) { return reinterpret_cast<unsigned char*>(v.data() + i); }, data_);
}

const Column* PointTable::find(const std::string& name) const {
  for (const auto& c : columns_) {
    if (c.name() == name) return &c;
  }
  return nullptr;
}
Column* PointTable::find(const std::string& name) {
  for (auto& c : columns_) {
    if (c.name() == name) return &c;
  }
  return nullptr;
}
const Column& PointTable::at(const std::string& name) const {
  if (const Column* c = find(name)) return *c;
  throw std::out_of_range("point table has no column '" + name + "'");
}
Column& PointTable::add(Column c) {
  if (has(c.name())) throw std::invalid_argument("point table already has a column '" + c.name() + "'");
  if (!columns_.empty() && c.size() != rows()) {
    throw std::invalid_argument("column '" + c.name() + "' has " + std::to_string(c.size()) +
                                " rows, the table has " + std::to_string(rows()));
  }
  columns_.push_back(std::move(c));
  return columns_.back();
}
void PointTable::resize(std::size_t rows) {
  for (auto& c : columns_) c.resize(rows);
}
void PointTable::reserve(std::size_t rows) {
  for (auto& c : columns_) c.reserve(rows);
}

}  // namespace georeg::io
