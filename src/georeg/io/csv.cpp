#include "georeg/io/csv.h"

#include <cmath>
#include <fstream>
#include <istream>
#include <limits>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/io/number_text.h"

namespace georeg::io {
namespace {

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return std::string(s);
}

std::string shorten(const std::string& s) {
  constexpr std::size_t kMax = 40;
  return s.size() <= kMax ? s : s.substr(0, kMax) + "...";
}

}  // namespace

CsvReader::CsvReader(const std::string& path) : source_(path) {
  auto f = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*f) throw InputError(path, "", "cannot open the CSV file (missing or unreadable)");
  owned_ = std::move(f);
  in_ = owned_.get();
  read_header();
}

CsvReader::CsvReader(std::istream& in, std::string source_name)
    : in_(&in), source_(std::move(source_name)) {
  read_header();
}

CsvReader::~CsvReader() = default;

bool CsvReader::read_record(std::vector<std::string>& out) {
  while (std::getline(*in_, buffer_)) {
    line_ = ++next_line_;
    if (!buffer_.empty() && buffer_.back() == '\r') buffer_.pop_back();
    std::string_view s = buffer_;
    const std::string first = trim(s);
    if (first.empty() || first.front() == '#') continue;
    out.clear();
    std::size_t i = 0;
    for (;;) {
      while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
      std::string field;
      if (i < s.size() && s[i] == '"') {
        ++i;
        bool closed = false;
        while (i < s.size()) {
          if (s[i] == '"') {
            if (i + 1 < s.size() && s[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            closed = true;
            ++i;
            break;
          }
          field += s[i++];
        }
        if (!closed)
          throw InputError(source_, InputError::line(line_),
                           "unterminated quoted field (expected a closing '\"' on the same line)");
        while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
        if (i < s.size() && s[i] != ',')
          throw InputError(source_, InputError::line(line_),
                           "expected ',' after a quoted field, got '" + std::string(1, s[i]) + "'");
      } else {
        const std::size_t end = s.find(',', i);
        field = trim(s.substr(i, end == std::string_view::npos ? std::string_view::npos : end - i));
        i = end == std::string_view::npos ? s.size() : end;
      }
      out.push_back(std::move(field));
      if (i >= s.size()) break;
      ++i;  // the ','
      if (i == s.size()) {  // trailing comma: one more empty field
        out.emplace_back();
        break;
      }
    }
    return true;
  }
  if (in_->bad()) throw InputError(source_, InputError::line(next_line_ + 1), "read error");
  return false;
}

void CsvReader::read_header() {
  if (!read_record(header_))
    throw InputError(source_, InputError::line(next_line_ + 1),
                     "empty file: expected a header row of column names");
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i].empty())
      throw InputError(source_, InputError::line(line_),
                       "empty column name in the header (column " + std::to_string(i + 1) + ")");
    for (std::size_t j = 0; j < i; ++j)
      if (header_[j] == header_[i])
        throw InputError(source_, InputError::line(line_), "duplicate column '" + header_[i] + "' in the header");
  }
}

bool CsvReader::has_column(std::string_view name) const {
  for (const auto& h : header_)
    if (h == name) return true;
  return false;
}

std::size_t CsvReader::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  std::string present;
  for (const auto& h : header_) present += (present.empty() ? "" : ", ") + h;
  throw InputError(source_, "header", "missing column '" + std::string(name) + "' (columns: " + present + ")");
}

bool CsvReader::next() {
  if (!read_record(fields_)) {
    fields_.clear();
    return false;
  }
  if (fields_.size() != header_.size())
    throw InputError(source_, InputError::line(line_),
                     "expected " + std::to_string(header_.size()) + " fields (as the header), got " +
                         std::to_string(fields_.size()));
  return true;
}

const std::string& CsvReader::field(std::size_t col) const {
  if (col >= fields_.size()) throw std::out_of_range("CsvReader::field: no such column or no current row");
  return fields_[col];
}

void CsvReader::fail(std::size_t col, const std::string& message) const {
  const std::string name = col < header_.size() ? header_[col] : "#" + std::to_string(col + 1);
  throw InputError(source_, InputError::line(line_) + ", column '" + name + "'", message);
}

void CsvReader::fail_line(const std::string& message) const {
  throw InputError(source_, InputError::line(line_), message);
}

double CsvReader::get_double(std::size_t col) const {
  double v = 0.0;
  if (!parse_double_text(field(col), v))
    fail(col, "expected a number, got '" + shorten(field(col)) + "'");
  return v;
}

double CsvReader::get_finite(std::size_t col) const {
  const double v = get_double(col);
  if (!std::isfinite(v)) fail(col, "expected a finite number, got '" + field(col) + "'");
  return v;
}

long long CsvReader::get_int(std::size_t col, long long lo, long long hi) const {
  long long v = 0;
  if (!parse_int_text(field(col), v)) fail(col, "expected an integer, got '" + shorten(field(col)) + "'");
  if (v < lo || v > hi)
    fail(col, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(v));
  return v;
}

// ---- writer ----------------------------------------------------------------

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> header) : name_(path) {
  owned_ = std::make_unique<std::ofstream>(path, std::ios::binary | std::ios::trunc);
  if (!*owned_) throw InputError(path, "", "cannot create the CSV file");
  out_ = owned_.get();
  columns_ = header.size();
  for (const auto& h : header) add(std::string_view(h));
  in_row_ = columns_;
  *out_ << row_ << '\n';
  row_.clear();
  in_row_ = 0;
}

CsvWriter::CsvWriter(std::ostream& out, std::vector<std::string> header) : out_(&out), name_("stream") {
  columns_ = header.size();
  for (const auto& h : header) add(std::string_view(h));
  *out_ << row_ << '\n';
  row_.clear();
  in_row_ = 0;
}

CsvWriter::~CsvWriter() {
  try {
    if (owned_ && owned_->is_open()) owned_->close();
  } catch (...) {
  }
}

void CsvWriter::sep() {
  if (in_row_++ > 0) row_ += ',';
}

CsvWriter& CsvWriter::add(double v) {
  sep();
  row_ += format_shortest(v);
  return *this;
}

CsvWriter& CsvWriter::add_time(double t) {
  sep();
  row_ += format_time(t);
  return *this;
}

CsvWriter& CsvWriter::add_int(long long v) {
  sep();
  row_ += std::to_string(v);
  return *this;
}

CsvWriter& CsvWriter::add(std::string_view text) {
  sep();
  const bool quote = text.find_first_of(",\"\n\r") != std::string_view::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' ' || text.front() == '\t' ||
                                        text.back() == '\t' || text.front() == '#'));
  if (text.find('\n') != std::string_view::npos)
    throw std::invalid_argument("CsvWriter: a field may not contain a line break");
  if (!quote) {
    row_ += text;
    return *this;
  }
  row_ += '"';
  for (char c : text) {
    if (c == '"') row_ += '"';
    row_ += c;
  }
  row_ += '"';
  return *this;
}

void CsvWriter::end_row() {
  if (in_row_ != columns_)
    throw std::logic_error("CsvWriter(" + name_ + "): row with " + std::to_string(in_row_) +
                           " fields, header has " + std::to_string(columns_));
  if (row_.empty()) row_ = "\"\"";  // one empty field: a blank line would be skipped on reading
  row_ += '\n';
  out_->write(row_.data(), static_cast<std::streamsize>(row_.size()));
  row_.clear();
  in_row_ = 0;
  ++rows_;
}

void CsvWriter::close() {
  if (owned_ && !owned_->is_open()) return;  // already closed
  out_->flush();
  if (owned_) owned_->close();
  if (!*out_) throw std::runtime_error("CsvWriter: writing " + name_ + " failed");
}

}  // namespace georeg::io
