#pragma once
// A small CSV reader / writer for the dataset folder (DESIGN.md §5).
//
// Format: comma-separated, first non-comment line is the header row of column
// names; lines starting with '#' and blank lines are skipped; spaces around a
// field are trimmed; a field may be double-quoted ("a, b" and "" for a quote
// inside), but may not span lines; "\r\n" line ends are accepted. Every row
// must have as many fields as the header.
//
// Errors are georeg::InputError naming the file, the line and, for a bad
// value, the column: "imu.csv:line 12, column 'gx': expected a number, got 'x'".
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace georeg::io {

class CsvReader {
 public:
  /// Opens a file and reads its header (InputError when missing or empty).
  explicit CsvReader(const std::string& path);
  /// Reads from a stream; `source_name` names it in errors.
  CsvReader(std::istream& in, std::string source_name);
  ~CsvReader();
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  const std::string& source() const { return source_; }
  const std::vector<std::string>& header() const { return header_; }
  bool has_column(std::string_view name) const;
  /// Index of a column; InputError naming the header line and the columns
  /// present when it is missing.
  std::size_t column(std::string_view name) const;

  /// Advances to the next data row; false at the end of the input.
  bool next();
  /// Line number (1-based) of the current row.
  std::size_t line() const { return line_; }
  std::size_t num_fields() const { return fields_.size(); }

  /// Raw text of a field of the current row.
  const std::string& field(std::size_t col) const;
  /// A number; "nan" / "inf" are accepted (check with std::isfinite or use get_finite).
  double get_double(std::size_t col) const;
  /// A finite number (NaN / inf are an error).
  double get_finite(std::size_t col) const;
  /// An integer in [lo, hi].
  long long get_int(std::size_t col, long long lo, long long hi) const;

  /// Throws InputError at the current line and column `col`.
  [[noreturn]] void fail(std::size_t col, const std::string& message) const;
  /// Throws InputError at the current line.
  [[noreturn]] void fail_line(const std::string& message) const;

 private:
  bool read_record(std::vector<std::string>& out);
  void read_header();

  std::unique_ptr<std::istream> owned_;
  std::istream* in_ = nullptr;
  std::string source_;
  std::vector<std::string> header_;
  std::vector<std::string> fields_;
  std::size_t line_ = 0;
  std::size_t next_line_ = 0;
  std::string buffer_;
};

/// Writes a CSV file with a header row. Numbers are written in the shortest
/// form that reads back bit-exactly.
class CsvWriter {
 public:
  /// Creates / truncates `path` (InputError when it cannot be created).
  CsvWriter(const std::string& path, std::vector<std::string> header);
  CsvWriter(std::ostream& out, std::vector<std::string> header);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  CsvWriter& add(double v);
  CsvWriter& add_time(double t);  ///< format_time(): "%.9f" when exact
  CsvWriter& add_int(long long v);
  CsvWriter& add(std::string_view text);  ///< quoted when it contains , " CR, starts with #, or has spaces at the ends; LF -> std::invalid_argument
  /// Ends the row; std::logic_error when the field count differs from the header.
  void end_row();
  std::size_t rows() const { return rows_; }
  /// Flushes; std::runtime_error when writing failed (disk full, ...).
  void close();

 private:
  void sep();
  std::unique_ptr<std::ofstream> owned_;
  std::ostream* out_ = nullptr;
  std::string name_;
  std::size_t columns_ = 0, in_row_ = 0, rows_ = 0;
  std::string row_;
};

}  // namespace georeg::io
