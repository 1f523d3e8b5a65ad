#include "georeg/model/xml_guard.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "georeg/common/error.h"

namespace georeg::model {
namespace {

constexpr std::string_view kCityGmlNs = "http://www.opengis.net/citygml/";

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool is_name_start(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':' || u >= 0x80;
}
bool is_name_char(char c) { return is_name_start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.'; }

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return out;
}

bool starts_with_ci(std::string_view text, std::size_t pos, std::string_view what) {
  return text.size() - pos >= what.size() && lower(text.substr(pos, what.size())) == what;
}

// "1.0" from "http://www.opengis.net/citygml/building/1.0" etc.; "" otherwise.
std::string citygml_version_of(std::string_view ns) {
  if (ns.substr(0, kCityGmlNs.size()) != kCityGmlNs) return "";
  const std::size_t slash = ns.rfind('/');
  std::string_view v = ns.substr(slash + 1);
  if (v.size() == 3 && v[0] >= '0' && v[0] <= '9' && v[1] == '.' && v[2] >= '0' && v[2] <= '9') return std::string(v);
  return "";
}

class Scanner {
 public:
  Scanner(std::string_view text, const std::string& name, const XmlGuardConfig& config)
      : t_(text), name_(name), config_(config) {}

  XmlInfo run() {
    check_encoding();
    std::size_t i = 0;
    if (t_.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // UTF-8 byte order mark
    if (t_.substr(i, 5) == "<?xml" && i + 5 < t_.size() && is_space(t_[i + 5])) i = xml_declaration(i);
    check_characters(utf8_);
    bool root_done = false;
    while (i < t_.size()) {
      const char c = t_[i];
      if (c != '<') {
        i = text(i, !stack_.empty());
        continue;
      }
      if (t_.compare(i, 4, "<!--") == 0) {
        i = skip_past(i, 4, "-->", "comment");
      } else if (t_.compare(i, 9, "<![CDATA[") == 0) {
        if (stack_.empty()) fail(i, "CDATA section outside the root element");
        i = skip_past(i, 9, "]]>", "CDATA section");
      } else if (starts_with_ci(t_, i, "<!doctype") || starts_with_ci(t_, i, "<!entity")) {
        fail(i, std::string("refusing a ") + (starts_with_ci(t_, i, "<!doctype") ? "<!DOCTYPE" : "<!ENTITY") +
                    " declaration: CityGML never needs a DTD, and entities are how XML files attack a "
                    "parser (external files, exponential expansion)");
      } else if (t_.compare(i, 2, "<!") == 0) {
        fail(i, "unexpected markup declaration '<!': expected an element, a comment or CDATA");
      } else if (t_.compare(i, 2, "<?") == 0) {
        if (starts_with_ci(t_, i, "<?xml") && i + 5 < t_.size() && (is_space(t_[i + 5]) || t_[i + 5] == '?'))
          fail(i, "XML declaration '<?xml ...?>' is only allowed at the very start of the file");
        i = skip_past(i, 2, "?>", "processing instruction");
      } else if (t_.compare(i, 2, "</") == 0) {
        i = end_tag(i);
        if (stack_.empty()) root_done = true;
      } else {
        if (root_done || (stack_.empty() && info_.elements > 0)) fail(i, "a second root element: expected end of file");
        i = start_tag(i);
        if (stack_.empty()) root_done = true;  // empty root element <a/>
      }
    }
    if (!stack_.empty()) {
      const auto& open = stack_.back();
      fail(t_.size(), "unexpected end of file: element <" + std::string(open.name) + "> opened at line " +
                          std::to_string(line_of_offset(t_, open.offset)) + " is not closed");
    }
    if (info_.elements == 0) fail(t_.size(), "no root element: expected an XML document");
    if (!versions_.empty()) info_.citygml_version = *std::max_element(versions_.begin(), versions_.end());
    return info_;
  }

 private:
  struct Open {
    std::string_view name;
    std::size_t offset;
  };

  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    offset = std::min(offset, t_.size());
    throw InputError(name_, InputError::line(line_of_offset(t_, offset)) + ", " + InputError::byte(offset), message);
  }

  // A byte scan for '<!DOCTYPE' only works on ASCII-compatible encodings.
  void check_encoding() const {
    const auto b = [&](std::size_t k) { return k < t_.size() ? static_cast<unsigned char>(t_[k]) : 0x100u; };
    if ((b(0) == 0xFE && b(1) == 0xFF) || (b(0) == 0xFF && b(1) == 0xFE) || (b(0) == 0 && b(1) == 0) ||
        (b(0) == 0 && b(1) == '<') || (b(0) == '<' && b(1) == 0) || (b(0) == 0x4C && b(1) == 0x6F))
      fail(0, "expected UTF-8 (or another ASCII-compatible encoding); UTF-16/UTF-32/EBCDIC model files are refused");
    const void* nul = std::memchr(t_.data(), 0, t_.size());
    if (nul) fail(static_cast<std::size_t>(static_cast<const char*>(nul) - t_.data()), "NUL byte: expected XML text");
  }

  // XML 1.0 characters: no C0 controls but tab, LF, CR; in UTF-8 documents
  // valid UTF-8 sequences (Xerces reports those errors without a usable line).
  void check_characters(bool utf8) const {
    for (std::size_t i = 0; i < t_.size(); ++i) {
      const auto c = static_cast<unsigned char>(t_[i]);
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\r')
        fail(i, "control character " + std::to_string(c) + ": not allowed in XML 1.0");
      if (c < 0x80 || !utf8) continue;
      std::size_t len = 0;  // 0: not a lead byte
      if (c >= 0xC2 && c <= 0xDF)
        len = 2;
      else if (c >= 0xE0 && c <= 0xEF)
        len = 3;
      else if (c >= 0xF0 && c <= 0xF4)
        len = 4;
      bool ok = len > 0 && i + len <= t_.size();
      for (std::size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(t_[i + k]) & 0xC0) == 0x80;
      if (ok && len == 3) {
        const auto c1 = static_cast<unsigned char>(t_[i + 1]);
        ok = !(c == 0xE0 && c1 < 0xA0) && !(c == 0xED && c1 >= 0xA0);  // overlong, surrogates
      }
      if (ok && len == 4) {
        const auto c1 = static_cast<unsigned char>(t_[i + 1]);
        ok = !(c == 0xF0 && c1 < 0x90) && !(c == 0xF4 && c1 >= 0x90);  // overlong, > U+10FFFF
      }
      if (!ok) fail(i, "invalid UTF-8 byte sequence: expected UTF-8 text (or declare the encoding)");
      i += len - 1;
    }
  }

  std::size_t xml_declaration(std::size_t i) {
    const std::size_t end = t_.find("?>", i);
    if (end == std::string_view::npos) fail(i, "unterminated XML declaration: expected '?>'");
    const std::string decl = lower(t_.substr(i, end - i));
    const std::size_t e = decl.find("encoding");
    if (e != std::string::npos) {
      std::size_t q = decl.find_first_of("\"'", e);
      if (q == std::string::npos) fail(i + e, "encoding in the XML declaration: expected a quoted name");
      const std::size_t q2 = decl.find(decl[q], q + 1);
      if (q2 == std::string::npos) fail(i + q, "encoding in the XML declaration: unterminated quote");
      const std::string enc = decl.substr(q + 1, q2 - q - 1);
      const bool ok = enc == "utf-8" || enc == "utf8" || enc == "us-ascii" || enc == "ascii" ||
                      enc.rfind("iso-8859-", 0) == 0 || enc.rfind("windows-125", 0) == 0 || enc == "latin1";
      utf8_ = enc == "utf-8" || enc == "utf8";
      if (!ok)
        fail(i + q + 1, "encoding '" + enc +
                            "': expected UTF-8, US-ASCII, ISO-8859-x or windows-125x (ASCII-compatible encodings)");
    }
    return end + 2;
  }

  std::size_t skip_past(std::size_t i, std::size_t skip, std::string_view terminator, const char* what) const {
    const std::size_t end = t_.find(terminator, i + skip);
    if (end == std::string_view::npos)
      fail(i, std::string("unterminated ") + what + ": expected '" + std::string(terminator) + "'");
    return end + terminator.size();
  }

  // Character data up to the next '<': only the predefined entities and
  // character references exist without a DTD.
  std::size_t text(std::size_t i, bool inside_root) const {
    std::size_t end = t_.find('<', i);
    if (end == std::string_view::npos) end = t_.size();
    for (std::size_t k = i; k < end; ++k) {
      const char c = t_[k];
      if (!inside_root && !is_space(c)) fail(k, "text outside the root element: expected '<'");
      if (c == '&') k = reference(k);
    }
    return end;
  }

  std::size_t reference(std::size_t k) const {
    const std::size_t semi = t_.find(';', k);
    if (semi == std::string_view::npos || semi - k > 12) fail(k, "'&' not starting an entity reference: expected &amp;");
    const std::string_view ref = t_.substr(k + 1, semi - k - 1);
    const bool predefined = ref == "lt" || ref == "gt" || ref == "amp" || ref == "quot" || ref == "apos";
    bool numeric = ref.size() >= 2 && ref[0] == '#';
    if (numeric) {
      const bool hex = ref[1] == 'x';
      const std::string_view digits = ref.substr(hex ? 2 : 1);
      numeric = !digits.empty() && std::all_of(digits.begin(), digits.end(), [&](char c) {
        return (c >= '0' && c <= '9') || (hex && ((c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F')));
      });
    }
    if (!predefined && !numeric)
      fail(k, "undefined entity reference '&" + std::string(ref) +
                  ";': expected &lt; &gt; &amp; &quot; &apos; or &#N; (no DTD, no entities)");
    return semi;
  }

  std::size_t name(std::size_t i, const char* what) const {
    if (i >= t_.size() || !is_name_start(t_[i])) fail(i, std::string("expected ") + what + " name");
    while (i < t_.size() && is_name_char(t_[i])) ++i;
    return i;
  }
  std::size_t spaces(std::size_t i) const {
    while (i < t_.size() && is_space(t_[i])) ++i;
    return i;
  }

  std::size_t start_tag(std::size_t i) {
    const std::size_t n0 = i + 1;
    std::size_t k = name(n0, "element");
    const std::string_view element = t_.substr(n0, k - n0);
    if (info_.elements == 0) info_.root_name = std::string(element);
    ++info_.elements;
    for (;;) {
      const std::size_t before = k;
      k = spaces(k);
      if (k >= t_.size()) fail(i, "unterminated start tag <" + std::string(element) + ">: expected '>'");
      if (t_[k] == '>' || t_.compare(k, 2, "/>") == 0) break;
      if (k == before) fail(k, "expected whitespace, '>' or '/>' in <" + std::string(element) + ">");
      const std::size_t a0 = k;
      k = name(k, "attribute");
      const std::string_view attr = t_.substr(a0, k - a0);
      k = spaces(k);
      if (k >= t_.size() || t_[k] != '=') fail(k, "attribute '" + std::string(attr) + "': expected '='");
      k = spaces(k + 1);
      if (k >= t_.size() || (t_[k] != '"' && t_[k] != '\''))
        fail(k, "attribute '" + std::string(attr) + "': expected a quoted value");
      const char q = t_[k];
      const std::size_t v0 = k + 1;
      const std::size_t v1 = t_.find(q, v0);
      if (v1 == std::string_view::npos) fail(k, "attribute '" + std::string(attr) + "': unterminated value");
      const std::string_view value = t_.substr(v0, v1 - v0);
      for (std::size_t j = v0; j < v1; ++j) {
        if (t_[j] == '<') fail(j, "'<' in the value of attribute '" + std::string(attr) + "': expected &lt;");
        if (t_[j] == '&') j = reference(j);
      }
      if (attr.substr(0, 5) == "xmlns") {
        const std::string v = citygml_version_of(value);
        if (!v.empty()) versions_.push_back(v);
      } else if (info_.srs_name.empty() && attr == "srsName") {
        info_.srs_name = std::string(value);
      }
      k = v1 + 1;
    }
    if (t_[k] == '/') return k + 2;  // empty element
    stack_.push_back({element, i});
    if (stack_.size() > config_.max_depth)
      fail(i, "elements nested deeper than " + std::to_string(config_.max_depth) + " levels");
    return k + 1;
  }

  std::size_t end_tag(std::size_t i) {
    std::size_t k = name(i + 2, "element");
    const std::string_view element = t_.substr(i + 2, k - i - 2);
    k = spaces(k);
    if (k >= t_.size() || t_[k] != '>') fail(k, "end tag </" + std::string(element) + ">: expected '>'");
    if (stack_.empty()) fail(i, "end tag </" + std::string(element) + "> without a start tag");
    const Open open = stack_.back();
    if (open.name != element)
      fail(i, "end tag </" + std::string(element) + ">: expected </" + std::string(open.name) +
                  "> (opened at line " + std::to_string(line_of_offset(t_, open.offset)) + ")");
    stack_.pop_back();
    return k + 1;
  }

  std::string_view t_;
  const std::string& name_;
  const XmlGuardConfig& config_;
  std::vector<Open> stack_;
  std::vector<std::string> versions_;
  XmlInfo info_;
  bool utf8_ = true;  // the default encoding of XML
};

}  // namespace

std::size_t line_of_offset(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

XmlInfo check_untrusted_xml(std::string_view text, const std::string& name, const XmlGuardConfig& config) {
  return Scanner(text, name, config).run();
}

}  // namespace georeg::model
