#pragma once
// Untrusted XML ([P] III-A input, issue 3 item 10). libcitygml's Xerces parser
// opens external entities (file:///dev/zero aborts the process) and expands
// nested entities for minutes; CityGML never needs a DTD. The guard refuses
// any <!DOCTYPE / <!ENTITY and checks well-formedness (tags balanced, quoted
// attributes, no stray '<'), reporting file and line, before libcitygml runs.
#include <cstddef>
#include <string>
#include <string_view>

namespace georeg::model {

/// What the guard learnt about the document.
struct XmlInfo {
  std::string root_name;        ///< e.g. "core:CityModel" or "CityModel"
  std::string citygml_version;  ///< "1.0", "2.0", "3.0" or "" (from the namespaces)
  std::string srs_name;         ///< first srsName="..." found (usually the envelope's)
  std::size_t elements = 0;
};

/// Limits of the guard.
struct XmlGuardConfig {
  /// Deepest element nesting accepted (real CityGML: ~15; deep nesting is a
  /// stack-exhaustion attack on recursive parsers).
  std::size_t max_depth = 256;
};

template <class V>
void describe(V& v, XmlGuardConfig& c) {
  v.field("max_depth", c.max_depth, "deepest element nesting accepted in model XML (CityGML needs ~15)");
}

/// Throws InputError(name, "line N, byte M", ...) for a DTD, an entity
/// declaration, a non-ASCII-compatible encoding (UTF-16/32 would hide a DTD
/// from a byte scan), or malformed XML (unbalanced or mismatched tags,
/// unquoted attributes, undefined entity references, NUL bytes, text outside
/// the root). `text` is the whole document.
XmlInfo check_untrusted_xml(std::string_view text, const std::string& name, const XmlGuardConfig& config = {});

/// 1-based line of a byte offset in text.
std::size_t line_of_offset(std::string_view text, std::size_t offset);

}  // namespace georeg::model
