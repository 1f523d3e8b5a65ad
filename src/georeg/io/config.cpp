#include "georeg/io/config.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

namespace georeg::io {
namespace config_detail {

std::string where(const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0) return "";
  return InputError::line(static_cast<std::size_t>(mark.line) + 1);
}

std::string where_key(const YAML::Mark& mark, const std::string& key_path) {
  std::string w = where(mark);
  return (w.empty() ? "" : w + ": ") + "key '" + key_path + "'";
}

void fail(const std::string& source, const YAML::Mark& mark, const std::string& key_path,
          const std::string& message) {
  throw InputError(source, where_key(mark, key_path), message);
}

std::string scalar_text(const YAML::Node& node, const std::string& source,
                        const std::string& key_path, const char* expected) {
  if (!node.IsScalar())
    fail(source, node.Mark(), key_path,
         std::string("expected ") + expected + ", got a " +
             (node.IsSequence() ? "sequence" : node.IsMap() ? "mapping" : "null value"));
  return node.Scalar();
}

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
}  // namespace

bool parse_bool(const YAML::Node& node, const std::string& source, const std::string& key_path) {
  const std::string t = lower(scalar_text(node, source, key_path, "true or false"));
  if (t == "true" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "no" || t == "off") return false;
  fail(source, node.Mark(), key_path, std::string("expected true or false, got '") + node.Scalar() + "'");
}

long long parse_signed(const YAML::Node& node, const std::string& source,
                       const std::string& key_path, long long lo, long long hi, const char* type) {
  const std::string t = scalar_text(node, source, key_path, type);
  long long v = 0;
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') ++b;
  const auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && ptr == e && (v < lo || v > hi)))
    fail(source, node.Mark(), key_path,
         std::string("integer '") + t + "' out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  if (t.empty() || ec != std::errc() || ptr != e)
    fail(source, node.Mark(), key_path, std::string("expected ") + type + ", got '" + t + "'");
  return v;
}

unsigned long long parse_unsigned(const YAML::Node& node, const std::string& source,
                                  const std::string& key_path, unsigned long long hi,
                                  const char* type) {
  const std::string t = scalar_text(node, source, key_path, type);
  unsigned long long v = 0;
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') ++b;
  const auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && ptr == e && v > hi))
    fail(source, node.Mark(), key_path,
         std::string("integer '") + t + "' out of range [0, " + std::to_string(hi) + "]");
  if (t.empty() || ec != std::errc() || ptr != e)
    fail(source, node.Mark(), key_path, std::string("expected ") + type + ", got '" + t + "'");
  return v;
}

double parse_double(const YAML::Node& node, const std::string& source, const std::string& key_path) {
  const std::string t = scalar_text(node, source, key_path, "a number");
  const std::string l = lower(t);
  if (l == ".nan" || l == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (l == ".inf" || l == "+.inf" || l == "inf" || l == "+inf") return std::numeric_limits<double>::infinity();
  if (l == "-.inf" || l == "-inf") return -std::numeric_limits<double>::infinity();
  double v = 0.0;
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') ++b;
  const auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec == std::errc::result_out_of_range)
    fail(source, node.Mark(), key_path, std::string("number '") + t + "' out of the range of a double");
  const bool letters = std::any_of(t.begin(), t.end(), [](unsigned char c) {
    return std::isalpha(c) && c != 'e' && c != 'E';
  });  // from_chars also takes "infinity", "nan(...)": only the YAML spellings above count
  if (t.empty() || ec != std::errc() || ptr != e || letters)
    fail(source, node.Mark(), key_path, std::string("expected a number, got '") + t + "'");
  return v;
}

std::string parse_string(const YAML::Node& node, const std::string& source,
                         const std::string& key_path) {
  if (node.IsNull()) return "";  // "key:" or "key: ~" = empty string
  return scalar_text(node, source, key_path, "a string");
}

std::string format_double(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);  // shortest round trip
  std::string s(buf, ec == std::errc() ? ptr : buf);
  // Keep it a float for YAML readers: "1" -> "1.0" (but leave exponent forms).
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\x%02x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string format_range(double lo, double hi, bool integral) {
  auto bound = [integral](double b) {
    if (integral && std::abs(b) < 9e15 && b == std::floor(b)) return std::to_string(static_cast<long long>(b));
    return format_double(b);
  };
  return std::string("[") + bound(lo) + ", " + bound(hi) + "]";
}

}  // namespace config_detail

YamlLoader::YamlLoader(YAML::Node node, std::string source, std::string prefix)
    : node_(std::move(node)), source_(std::move(source)), prefix_(std::move(prefix)) {
  if (node_ && !node_.IsMap() && !node_.IsNull()) {
    const std::string what = prefix_.empty() ? "the document" : std::string("section '") + prefix_.substr(0, prefix_.size() - 1) + "'";
    throw InputError(source_, config_detail::where(node_.Mark()),
                     std::string("expected a mapping of keys for ") + what);
  }
}

YAML::Node YamlLoader::child(const char* key) const {
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (const auto& kv : node_) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

void YamlLoader::finish() const {
  if (!node_ || !node_.IsMap()) return;
  std::set<std::string> keys;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar())
      config_detail::fail(source_, kv.first.Mark(), prefix_ + "?", "expected a plain key");
    const std::string& k = kv.first.Scalar();
    if (!keys.insert(k).second)
      config_detail::fail(source_, kv.first.Mark(), prefix_ + k, "duplicate key");
    if (seen_.count(k)) continue;
    std::string known;
    for (const auto& s : seen_) {
      if (!known.empty()) known += ", ";
      known += s;
    }
    config_detail::fail(source_, kv.first.Mark(), prefix_ + k,
                        std::string("unknown key (known here: ") + (known.empty() ? "none" : known) + ")");
  }
}

std::string YamlDumper::str() const {
  std::string out;
  for (const Line& l : lines_) {
    const std::string pad(static_cast<std::size_t>(l.indent), ' ');
    std::istringstream doc(l.comment);
    std::string line;
    while (std::getline(doc, line)) out += pad + "# " + line + "\n";
    out += pad + l.text + "\n";
  }
  return out;
}

YAML::Node parse_yaml(const std::string& text, const std::string& source_name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source_name, config_detail::where(e.mark), std::string("YAML syntax error: ") + e.msg);
  }
}

YAML::Node read_yaml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the YAML file (missing or unreadable)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_yaml(ss.str(), path);
}

YAML::Node overrides_to_yaml(const std::vector<std::string>& overrides) {
  YAML::Node root(YAML::NodeType::Map);
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const std::string& o = overrides[i];
    const std::string source = std::string("override ") + std::to_string(i + 1) + " '" + o + "'";
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(source, "", "expected key.path=value");
    const std::string path = o.substr(0, eq);
    const YAML::Node value = parse_yaml(o.substr(eq + 1), source);
    // Walk / create the nested maps a.b.c.
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (;;) {
      const std::size_t dot = path.find('.', start);
      parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    YAML::Node cur = root;
    for (std::size_t p = 0; p < parts.size(); ++p) {
      if (parts[p].empty()) throw InputError(source, "", std::string("empty key in '") + path + "'");
      if (p + 1 == parts.size()) {
        cur[parts[p]] = value;
      } else {
        YAML::Node next = cur[parts[p]];
        if (!next.IsDefined() || next.IsNull()) {
          next = YAML::Node(YAML::NodeType::Map);
          cur[parts[p]] = next;
        } else if (!next.IsMap()) {
          throw InputError(source, "", std::string("'") + parts[p] + "' was given a value by an earlier override");
        }
        cur.reset(next);
      }
    }
  }
  return root;
}

}  // namespace georeg::io
