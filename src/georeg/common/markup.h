#pragma once
// Escaping text for XML and HTML (CityGML written by the simulator, the HTML
// report): & < > " ' become entities valid in both.
#include <string>

namespace georeg {

inline std::string markup_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace georeg
