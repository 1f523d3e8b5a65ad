#include "georeg/geo/srs.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <string_view>
#include <vector>

#include "georeg/common/error.h"
#include "georeg/geo/proj_handle.h"

namespace georeg::geo {
namespace {

constexpr const char* kAcceptedForms =
    "expected one of EPSG:<code>, urn:ogc:def:crs:EPSG:[<version>]:<code>, "
    "urn:ogc:def:crs,crs:EPSG::<code>,crs:EPSG::<code>, "
    "http://www.opengis.net/def/crs/EPSG/0/<code>, "
    "urn:adv:crs:<horizontal>[*<height>[*<geoid>]] (e.g. ETRS89_UTM32*DE_DHHN2016_NH*GCG2016)";

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool starts_with_ci(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && lower(s.substr(0, prefix.size())) == prefix;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t pos = s.find(sep, start);
    parts.push_back(s.substr(start, pos == std::string_view::npos ? std::string_view::npos : pos - start));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return parts;
}

class Parser {
 public:
  Parser(const std::string& input, const std::string& source) : input_(input), source_(source) {}

  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(source_, InputError::field("srsName"),
                     "cannot use CRS name '" + input_ + "': " + why);
  }

  /// A positive decimal EPSG code, nothing else.
  int code(std::string_view s) const {
    int value = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || value <= 0 || s.size() > 7)
    {
      std::string msg(1, '\'');
      msg.append(s);
      msg += "' is not an EPSG code (a positive integer); ";
      fail(msg + kAcceptedForms);
    }
    return value;
  }

  /// "EPSG:<code>", "EPSG::<code>", "EPSG:<version>:<code>", "EPSG:<code>+<code>".
  void epsg_reference(std::string_view s, bool allow_plus) {
    if (!starts_with_ci(s, "epsg:")) fail(std::string("unknown authority; ") + kAcceptedForms);
    s.remove_prefix(5);
    const std::size_t colon = s.find(':');
    if (colon != std::string_view::npos) {  // version (possibly empty) before the code
      const std::string_view version = s.substr(0, colon);
      for (char c : version)
        if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.')
          fail("bad EPSG version '" + std::string(version) + "'; " + kAcceptedForms);
      s.remove_prefix(colon + 1);
    }
    if (allow_plus) {
      for (std::string_view part : split(s, '+')) codes_.push_back(code(part));
    } else {
      codes_.push_back(code(s));
    }
  }

  /// "http(s)://www.opengis.net/def/crs/EPSG/<version>/<code>".
  bool opengis_url(std::string_view s) {
    for (const char* prefix : {"http://www.opengis.net/def/crs/", "https://www.opengis.net/def/crs/"}) {
      if (!starts_with_ci(s, prefix)) continue;
      std::string_view rest = s.substr(std::string_view(prefix).size());
      const auto parts = split(rest, '/');
      if (parts.size() != 3 || lower(parts[0]) != "epsg")
        fail(std::string("expected .../def/crs/EPSG/<version>/<code>; ") + kAcceptedForms);
      codes_.push_back(code(parts[2]));
      return true;
    }
    return false;
  }

  void adv(std::string_view s) {
    // AdV (Arbeitsgemeinschaft der Vermessungsverwaltungen) CRS names of the
    // German 3D building models: <horizontal>*<height system>*<geoid>.
    struct Name {
      const char* name;
      int epsg;
    };
    static constexpr Name kHorizontal[] = {
        {"etrs89_utm31", 25831}, {"etrs89_utm32", 25832}, {"etrs89_utm33", 25833},
        {"etrs89_lat-lon", 4258}, {"de_dhdn_3gk2", 31466}, {"de_dhdn_3gk3", 31467},
        {"de_dhdn_3gk4", 31468}, {"de_dhdn_3gk5", 31469}};
    static constexpr Name kVertical[] = {{"de_dhhn2016_nh", 7837},
                                         {"de_dhhn92_nh", 5783},
                                         {"de_dhhn85_nn", 5784},
                                         {"de_snn76_hn", 5785}};
    const auto parts = split(s, '*');
    if (parts.size() > 3) fail("an AdV name has at most 3 '*'-separated parts");
    auto lookup = [&](std::string_view part, const auto& table, const char* what) {
      const std::string key = lower(part);
      for (const Name& n : table)
        if (key == n.name) return n.epsg;
      std::string known;
      for (const Name& n : table) known += (known.empty() ? "" : ", ") + std::string(n.name);
      fail("unknown AdV " + std::string(what) + " '" + std::string(part) + "' (known: " + known + ")");
    };
    codes_.push_back(lookup(parts[0], kHorizontal, "horizontal CRS"));
    if (parts.size() >= 2) codes_.push_back(lookup(parts[1], kVertical, "height system"));
    if (parts.size() == 3) {
      if (parts[2].empty()) fail("empty AdV geoid name after '*'");
      geoid_ = std::string(parts[2]);
    }
  }

  SrsInfo run() {
    std::string_view s = input_;
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    if (s.empty()) fail(std::string("empty; ") + kAcceptedForms);

    if (starts_with_ci(s, "urn:adv:crs:")) {
      adv(s.substr(12));
    } else if (starts_with_ci(s, "urn:ogc:def:crs,") || starts_with_ci(s, "urn:x-ogc:def:crs,")) {
      const auto parts = split(s.substr(s.find(',') + 1), ',');
      for (std::string_view part : parts) {
        if (!starts_with_ci(part, "crs:")) fail(std::string("compound URN parts start with 'crs:'; ") + kAcceptedForms);
        epsg_reference(part.substr(4), false);
      }
    } else if (starts_with_ci(s, "urn:ogc:def:crs:") || starts_with_ci(s, "urn:x-ogc:def:crs:")) {
      std::string_view rest = s.substr(s.find("crs:") + 4);
      if (starts_with_ci(rest, "ogc:")) {
        // urn:ogc:def:crs:OGC:1.3:CRS84 (WGS 84 lon/lat) and CRS84h.
        const std::string tail = lower(rest.substr(rest.rfind(':') + 1));
        if (tail == "crs84") codes_.push_back(4326);
        else if (tail == "crs84h") codes_.push_back(4979);
        else fail("unknown OGC CRS '" + std::string(rest) + "' (known: CRS84, CRS84h)");
      } else {
        epsg_reference(rest, false);
      }
    } else if (starts_with_ci(s, "http://www.opengis.net/def/crs-compound?") ||
               starts_with_ci(s, "https://www.opengis.net/def/crs-compound?")) {
      const auto parts = split(s.substr(s.find('?') + 1), '&');
      for (std::string_view part : parts) {
        const std::size_t eq = part.find('=');
        if (eq == std::string_view::npos || !opengis_url(part.substr(eq + 1)))
          fail(std::string("expected crs-compound?1=<url>&2=<url>; ") + kAcceptedForms);
      }
    } else if (!opengis_url(s)) {
      epsg_reference(s, true);
    }
    return resolve();
  }

 private:
  SrsInfo resolve() {
    PJ_CONTEXT* ctx = detail::thread_context();
    SrsInfo info;
    info.original = input_;
    info.geoid_name = geoid_;
    auto add = [&](int code, const PJ* crs) {
      const PJ_TYPE type = proj_get_type(crs);
      switch (type) {
        case PJ_TYPE_PROJECTED_CRS:
        case PJ_TYPE_GEOGRAPHIC_2D_CRS:
        case PJ_TYPE_GEOGRAPHIC_3D_CRS:
        case PJ_TYPE_GEODETIC_CRS:
          if (info.horizontal_epsg != 0)
            fail("names two horizontal CRSs (EPSG:" + std::to_string(info.horizontal_epsg) +
                 " and EPSG:" + std::to_string(code) + ")");
          info.horizontal_epsg = code;
          break;
        case PJ_TYPE_VERTICAL_CRS:
          if (info.vertical_epsg != 0)
            fail("names two vertical CRSs (EPSG:" + std::to_string(info.vertical_epsg) +
                 " and EPSG:" + std::to_string(code) + ")");
          info.vertical_epsg = code;
          info.vertical_name = proj_get_name(crs);
          break;
        default:
          fail("EPSG:" + std::to_string(code) + " is neither a horizontal nor a vertical CRS");
      }
    };
    for (int code : codes_) {
      detail::PjPtr crs = detail::epsg_crs(ctx, code);
      if (!crs) fail("EPSG:" + std::to_string(code) + " is not a CRS in PROJ's EPSG database");
      if (proj_get_type(crs.get()) == PJ_TYPE_COMPOUND_CRS) {
        for (int i = 0; i < 2; ++i) {
          detail::PjPtr sub(proj_crs_get_sub_crs(ctx, crs.get(), i));
          const char* id = sub ? proj_get_id_code(sub.get(), 0) : nullptr;
          const char* auth = sub ? proj_get_id_auth_name(sub.get(), 0) : nullptr;
          if (!id || !auth || lower(auth) != "epsg")
            fail("compound EPSG:" + std::to_string(code) + " has a component without an EPSG code");
          add(std::stoi(id), sub.get());
        }
      } else {
        add(code, crs.get());
      }
    }
    if (info.horizontal_epsg == 0) fail("names no horizontal CRS (only a vertical one)");
    info.normalized = "EPSG:" + std::to_string(info.horizontal_epsg);
    return info;
  }

  const std::string& input_;
  const std::string& source_;
  std::vector<int> codes_;
  std::string geoid_;
};

}  // namespace

std::string SrsInfo::compound() const {
  if (!has_vertical()) return normalized;
  return normalized + "+" + std::to_string(vertical_epsg);
}

SrsInfo parse_srs_name(const std::string& srs_name, const std::string& source) {
  return Parser(srs_name, source).run();
}

}  // namespace georeg::geo
