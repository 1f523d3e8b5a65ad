#pragma once
// A generic point table: named, typed columns of equal length. Shared by the
// PLY and PCD readers (any scalar type of either format, kept typed; read any
// column as double when the type does not matter).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace georeg::io {

/// Scalar types of PLY (int8 … float64) and PCD (I/U/F of 1, 2, 4, 8 bytes).
enum class ScalarType : std::uint8_t {
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat32,
  kFloat64,
};
/// Size of one value in bytes.
std::size_t scalar_size(ScalarType t);
/// PLY spelling ("char", "uchar", "short", …, "float", "double"; "int64"/"uint64" for the 64-bit integers).
const char* scalar_ply_name(ScalarType t);
/// Parses a PLY type name, both the old ("uchar") and the sized ("uint8") spellings.
std::optional<ScalarType> parse_ply_scalar(const std::string& name);
bool is_float(ScalarType t);
bool is_signed(ScalarType t);

/// One column; storage is a vector of the exact type.
class Column {
 public:
  using Data = std::variant<std::vector<std::int8_t>, std::vector<std::uint8_t>, std::vector<std::int16_t>,
                            std::vector<std::uint16_t>, std::vector<std::int32_t>, std::vector<std::uint32_t>,
                            std::vector<std::int64_t>, std::vector<std::uint64_t>, std::vector<float>,
                            std::vector<double>>;

  Column(std::string name, ScalarType type, std::size_t rows = 0);
  template <class T>
  Column(std::string name, std::vector<T> values) : name_(std::move(name)), data_(std::move(values)) {}

  const std::string& name() const { return name_; }
  ScalarType type() const { return static_cast<ScalarType>(data_.index()); }
  std::size_t size() const;
  void resize(std::size_t rows);
  void reserve(std::size_t rows);

  /// Value of row i converted to double (exact for every type but 64-bit integers beyond 2^53).
  double get(std::size_t i) const;
  /// Stores v into row i, converted to the column type (rounded to nearest and
  /// clamped to the type's range for integer columns; NaN stores 0 there).
  void set(std::size_t i, double v);
  /// Appends v converted as in set().
  void push_back(double v);
  /// The whole column as double.
  std::vector<double> to_double() const;

  /// Typed access; throws std::logic_error when T is not the column type.
  template <class T>
  const std::vector<T>& values() const;
  template <class T>
  std::vector<T>& values();

  const Data& data() const { return data_; }
  Data& data() { return data_; }
  /// Raw bytes of row i (host byte order), scalar_size(type()) long.
  const unsigned char* row_bytes(std::size_t i) const;
  unsigned char* row_bytes(std::size_t i);

 private:
  std::string name_;
  Data data_;
};

/// Named columns, all of `rows()` entries.
class PointTable {
 public:
  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }
  std::size_t num_columns() const { return columns_.size(); }
  const std::vector<Column>& columns() const { return columns_; }
  std::vector<Column>& columns() { return columns_; }

  /// nullptr when absent.
  const Column* find(const std::string& name) const;
  Column* find(const std::string& name);
  /// Throws std::out_of_range naming the column when absent.
  const Column& at(const std::string& name) const;
  bool has(const std::string& name) const { return find(name) != nullptr; }

  /// Adds a column; throws std::invalid_argument on a duplicate name or a length
  /// different from rows() (unless the table is empty).
  Column& add(Column c);
  Column& add(const std::string& name, ScalarType type) { return add(Column(name, type, rows())); }
  void resize(std::size_t rows);
  void reserve(std::size_t rows);

 private:
  std::vector<Column> columns_;
};

template <class T>
const std::vector<T>& Column::values() const {
  if (auto* v = std::get_if<std::vector<T>>(&data_)) return *v;
  throw std::logic_error("column '" + name_ + "' accessed with the wrong type (stored as " +
                         scalar_ply_name(type()) + ")");
}
template <class T>
std::vector<T>& Column::values() {
  if (auto* v = std::get_if<std::vector<T>>(&data_)) return *v;
  throw std::logic_error("column '" + name_ + "' accessed with the wrong type (stored as " +
                         scalar_ply_name(type()) + ")");
}

}  // namespace georeg::io
