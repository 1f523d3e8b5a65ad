#include "georeg/model/citygml_reader.h"

#include <citygml/citygml.h>
#include <citygml/citygmllogger.h>
#include <citygml/citymodel.h>
#include <citygml/cityobject.h>
#include <citygml/envelope.h>
#include <citygml/geometry.h>
#include <citygml/linearring.h>
#include <citygml/polygon.h>
#include <xercesc/framework/MemBufInputSource.hpp>
#include <xercesc/sax/SAXParseException.hpp>
#include <xercesc/sax2/DefaultHandler.hpp>
#include <xercesc/sax2/SAX2XMLReader.hpp>
#include <xercesc/sax2/XMLReaderFactory.hpp>
#include <xercesc/util/PlatformUtils.hpp>
#include <xercesc/util/XMLString.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_set>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/model/model_crs.h"
#include "georeg/model/model_file.h"
#include "georeg/model/polygon_filter.h"
#include "georeg/model/xml_guard.h"

namespace georeg::model {
namespace {

using COT = citygml::CityObject::CityObjectsType;
using GT = citygml::Geometry::GeometryType;

// libcitygml logs an error for every AdV core:externalReference it cannot
// parse (thousands per NRW tile) and a warning for every element it skips.
// This logger counts them (ReadStats::log_messages_suppressed), keeps the
// last error for error reports and forwards each at debug level only.
class CountingLogger final : public citygml::CityGMLLogger {
 public:
  CountingLogger() : CityGMLLogger(LOGLEVEL::LL_WARNING) {}
  void log(LOGLEVEL level, const std::string& message, const char*, int) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
    if (message.find("externalreference") != std::string::npos ||
        message.find("externalobject") != std::string::npos)
      ++external_reference_;
    if (level == LOGLEVEL::LL_ERROR) last_error_ = message;
    if (first_.empty()) first_ = message;
    spdlog::debug("libcitygml: {}", message);
  }
  std::size_t count() const { return count_; }
  std::size_t external_reference() const { return external_reference_; }
  const std::string& last_error() const { return last_error_; }
  const std::string& first() const { return first_; }

 private:
  mutable std::mutex mutex_;
  mutable std::size_t count_ = 0, external_reference_ = 0;
  mutable std::string last_error_, first_;
};

std::string transcode(const XMLCh* s) {
  if (!s) return "";
  char* c = xercesc::XMLString::transcode(s);
  std::string out = c ? c : "";
  xercesc::XMLString::release(&c);
  return out;
}

// Xerces' own well-formedness verdict, with the settings libcitygml uses
// (SAX2, namespaces off, no validation), before libcitygml parses: libcitygml
// 2.4.3 (built without NDEBUG) lets a SAXParseException escape without
// deleting its parser, leaking it for every malformed file.
class ThrowOnFatal final : public xercesc::DefaultHandler {
 public:
  void fatalError(const xercesc::SAXParseException& e) override { throw e; }
};

void check_with_xerces(const std::string& text, const std::string& name) {
  static std::once_flag once;
  std::call_once(once, [] { xercesc::XMLPlatformUtils::Initialize(); });  // reference-counted, as libcitygml does
  std::unique_ptr<xercesc::SAX2XMLReader> parser(xercesc::XMLReaderFactory::createXMLReader());
  parser->setFeature(xercesc::XMLUni::fgSAX2CoreNameSpaces, false);
  parser->setFeature(xercesc::XMLUni::fgSAX2CoreValidation, false);
  parser->setFeature(xercesc::XMLUni::fgXercesLoadExternalDTD, false);
  parser->setFeature(xercesc::XMLUni::fgXercesDisableDefaultEntityResolution, true);
  ThrowOnFatal handler;
  parser->setContentHandler(&handler);
  parser->setErrorHandler(&handler);
  xercesc::MemBufInputSource source(reinterpret_cast<const XMLByte*>(text.data()), text.size(), "model", false);
  try {
    parser->parse(source);
  } catch (const xercesc::SAXParseException& e) {
    throw InputError(name,
                     InputError::line(static_cast<std::size_t>(e.getLineNumber())) + ", column " +
                         std::to_string(e.getColumnNumber()),
                     "malformed XML: " + transcode(e.getMessage()));
  } catch (const xercesc::XMLException& e) {
    throw InputError(name, "", "XML parser failure: " + transcode(e.getMessage()));
  }
}

bool is_building_unit(COT t) { return t == COT::COT_Building || t == COT::COT_BuildingPart; }

// Semantic type of a boundary-surface object; false for objects that are not one.
bool surface_type_of(COT t, SurfaceType* type) {
  switch (t) {
    case COT::COT_WallSurface: *type = SurfaceType::kWall; return true;
    case COT::COT_RoofSurface:
    case COT::COT_OuterCeilingSurface: *type = SurfaceType::kRoof; return true;
    case COT::COT_GroundSurface:
    case COT::COT_OuterFloorSurface: *type = SurfaceType::kGround; return true;
    case COT::COT_ClosureSurface: *type = SurfaceType::kClosure; return true;
    default: return false;
  }
}

// Objects inside buildings that are not part of the outer LoD2 hull: interior
// (LoD4) surfaces and rooms, and openings (the holes of walls, LoD3+).
bool is_interior_or_opening(COT t) {
  return t == COT::COT_InteriorWallSurface || t == COT::COT_FloorSurface || t == COT::COT_CeilingSurface ||
         t == COT::COT_Room || t == COT::COT_BuildingFurniture || t == COT::COT_IntBuildingInstallation ||
         t == COT::COT_Window || t == COT::COT_Door;
}

SurfaceType surface_type_of_geometry(GT t) {
  switch (t) {
    case GT::GT_Wall: return SurfaceType::kWall;
    case GT::GT_Roof:
    case GT::GT_OuterCeiling: return SurfaceType::kRoof;
    case GT::GT_Ground:
    case GT::GT_OuterFloor: return SurfaceType::kGround;
    case GT::GT_Closure: return SurfaceType::kClosure;
    default: return SurfaceType::kOther;
  }
}

// libcitygml names polygons without gml:id "genID_<file>_<line>_<column>";
// keep "genID_<line>_<column>" (unique within the file, free of paths).
std::string clean_id(const std::string& id) {
  if (id.rfind("genID_", 0) != 0) return id;
  const std::size_t col = id.rfind('_');
  if (col == std::string::npos || col < 6) return id;
  const std::size_t line = id.rfind('_', col - 1);
  if (line == std::string::npos || line < 5) return id;
  return "genID_" + id.substr(line + 1);
}

std::vector<Eigen::Vector3d> ring_of(const citygml::LinearRing& ring) {
  std::vector<Eigen::Vector3d> out;
  const auto& v = ring.getVertices();
  out.reserve(v.size());
  for (const auto& p : v) out.emplace_back(p.x, p.y, p.z);
  if (out.size() > 1 && out.front() == out.back()) out.pop_back();  // GML rings repeat the first vertex
  return out;
}

class Walker {
 public:
  Walker(const ReaderOptions& options, CityModel& model)
      : options_(options), model_(model), max_lod_(static_cast<unsigned>(std::max(0.0, std::floor(options.max_lod)))) {}

  void root(const citygml::CityObject& o) {
    if (o.getType() == COT::COT_Building) {
      unit(o);
    } else {
      ++model_.stats.notes["objects_skipped_" + o.getTypeAsString()];
    }
  }

 private:
  // A Building or BuildingPart: its boundary surfaces first, then its parts,
  // then its own (solid) geometry, all of the highest LoD <= max_lod found in
  // the unit (parts choose their own).
  void unit(const citygml::CityObject& o) {
    if (o.getType() == COT::COT_Building)
      ++model_.stats.buildings;
    else
      ++model_.stats.notes["building_parts"];
    int lod = -1, any_lod = -1;
    unit_lod(o, true, max_lod_, &lod);
    unit_lod(o, true, std::numeric_limits<unsigned>::max(), &any_lod);
    if (lod < 0 && any_lod >= 0) ++model_.stats.notes["units_without_lod_le_max"];  // e.g. LoD3 only
    children_then_own(o, o.getId(), lod, std::nullopt);
  }

  void children_then_own(const citygml::CityObject& o, const std::string& building, int lod,
                         std::optional<SurfaceType> type) {
    for (unsigned i = 0; i < o.getChildCityObjectsCount(); ++i) {
      const citygml::CityObject& c = o.getChildCityObject(i);
      SurfaceType t = SurfaceType::kOther;
      if (is_building_unit(c.getType())) {
        unit(c);
      } else if (is_interior_or_opening(c.getType())) {
        ++model_.stats.notes["interior_or_opening_skipped"];
      } else if (surface_type_of(c.getType(), &t)) {
        children_then_own(c, building, lod, t);
      } else {  // BuildingInstallation and other exterior parts: typed surfaces inside, untyped own geometry
        children_then_own(c, building, lod, std::nullopt);
      }
    }
    for (unsigned i = 0; i < o.getGeometriesCount(); ++i) geometry(o.getGeometry(i), building, lod, type);
    if (o.getImplicitGeometryCount() > 0) model_.stats.notes["implicit_geometries_ignored"] += o.getImplicitGeometryCount();
  }

  // Highest LoD <= max_lod of the unit's geometries (excluding nested parts).
  void unit_lod(const citygml::CityObject& o, bool top, unsigned max_lod, int* lod) const {
    if (!top && (is_building_unit(o.getType()) || is_interior_or_opening(o.getType()))) return;
    for (unsigned i = 0; i < o.getGeometriesCount(); ++i) geometry_lod(o.getGeometry(i), max_lod, lod);
    for (unsigned i = 0; i < o.getChildCityObjectsCount(); ++i) unit_lod(o.getChildCityObject(i), false, max_lod, lod);
  }
  void geometry_lod(const citygml::Geometry& g, unsigned max_lod, int* lod) const {
    if (g.getLOD() <= max_lod && g.getPolygonsCount() > 0) *lod = std::max(*lod, static_cast<int>(g.getLOD()));
    for (unsigned i = 0; i < g.getGeometriesCount(); ++i) geometry_lod(g.getGeometry(i), max_lod, lod);
  }

  void geometry(const citygml::Geometry& g, const std::string& building, int lod, std::optional<SurfaceType> type) {
    if (static_cast<int>(g.getLOD()) == lod) {
      const SurfaceType t = type ? *type : surface_type_of_geometry(g.getType());
      for (unsigned i = 0; i < g.getPolygonsCount(); ++i) polygon(*g.getPolygon(i), building, t);
    } else if (g.getPolygonsCount() > 0) {
      model_.stats.notes["polygons_of_other_lod_skipped"] += g.getPolygonsCount();
    }
    for (unsigned i = 0; i < g.getGeometriesCount(); ++i) geometry(g.getGeometry(i), building, lod, type);
  }

  void polygon(const citygml::Polygon& p, const std::string& building, SurfaceType type) {
    ReadStats& st = model_.stats;
    // Each polygon counts once: xlinked lod2Solid faces are the very objects
    // of the boundary surfaces walked before, and a gml:id is unique.
    const std::string id = clean_id(p.getId());
    const bool new_object = seen_objects_.insert(&p).second;
    const bool new_id = seen_ids_.insert(id).second;
    if (!new_object || !new_id) {
      ++st.duplicates_skipped;
      if (new_object) ++st.notes["duplicate_gml_id_other_object"];
      return;
    }
    Polygon out;
    out.id = id;
    out.building = building;
    out.type = type;
    if (p.exteriorRing()) {  // else: no rings, skipped as degenerate
      out.rings.push_back(ring_of(*p.exteriorRing()));
      for (const auto& hole : p.interiorRings())
        if (hole) out.rings.push_back(ring_of(*hole));
    }
    keep_polygon(std::move(out), options_, model_);
  }

  const ReaderOptions& options_;
  CityModel& model_;
  unsigned max_lod_;
  std::unordered_set<const void*> seen_objects_;
  std::unordered_set<std::string> seen_ids_;
};

// "... at line 12, column 3 ..." in libcitygml messages.
std::string where_of_message(const std::string& message) {
  static constexpr std::string_view kKey = "line ";
  for (std::size_t at = message.find(kKey); at != std::string::npos; at = message.find(kKey, at + 1)) {
    std::size_t digits = at + kKey.size();
    unsigned long value = 0;
    std::size_t end = digits;
    while (end < message.size() && message[end] >= '0' && message[end] <= '9')
      value = value * 10 + static_cast<unsigned long>(message[end++] - '0');
    if (end > digits) return InputError::line(value);
  }
  return std::string();
}

}  // namespace

CityModel read_citygml_string(const std::string& text, const std::string& name, const ReaderOptions& options) {
  Stopwatch watch;
  // Untrusted XML: refuse DTDs/entities and malformed documents before Xerces sees them.
  const XmlInfo info = check_untrusted_xml(text, name);
  if (info.citygml_version.empty())
    throw InputError(name, InputError::line(1),
                     "no CityGML namespace (http://www.opengis.net/citygml/1.0 or /2.0) in root element <" +
                         info.root_name + ">: expected a CityGML document");
  if (info.citygml_version != "1.0" && info.citygml_version != "2.0")
    throw InputError(name, InputError::line(1),
                     "CityGML " + info.citygml_version + " (namespace http://www.opengis.net/citygml/" +
                         info.citygml_version +
                         ") is not supported by libcitygml 2.4.3: expected CityGML 1.0 or 2.0 (convert the "
                         "file to CityGML 2.0 or CityJSON)");

  check_with_xerces(text, name);

  citygml::ParserParams params;
  params.tesselate = false;    // we triangulate the rings ourselves (triangulate.h)
  params.keepVertices = true;  // keep the ring vertices after finish()
  params.optimize = false;     // never merge polygons: their ids and types matter
  auto logger = std::make_shared<CountingLogger>();
  std::shared_ptr<const citygml::CityModel> city;
  {
    std::istringstream stream(text);  // parse the very bytes that passed the guard
    try {
      city = citygml::load(stream, params, logger);
    } catch (const xercesc::SAXParseException& e) {
      throw InputError(name,
                       InputError::line(static_cast<std::size_t>(e.getLineNumber())) + ", column " +
                           std::to_string(e.getColumnNumber()),
                       "malformed XML: " + transcode(e.getMessage()));
    } catch (const std::exception& e) {
      throw InputError(name, where_of_message(logger->last_error()), std::string("libcitygml failed: ") + e.what());
    } catch (...) {
      throw InputError(name, where_of_message(logger->last_error()),
                       "libcitygml failed on this file" +
                           (logger->last_error().empty() ? std::string() : ": " + logger->last_error()));
    }
  }
  if (!city)
    throw InputError(name, where_of_message(logger->last_error()),
                     "libcitygml returned no city model (CityGML " + info.citygml_version + ", root <" +
                         info.root_name + ">)" + (logger->last_error().empty() ? "" : ": " + logger->last_error()));

  CityModel model;
  std::string srs = city->getSRSName();  // empty in libcitygml 2.4.3
  if (srs.empty()) srs = city->getEnvelope().srsName();
  if (srs.empty()) srs = info.srs_name;  // first srsName="..." of the file
  set_model_crs(model, srs, options, name);

  Walker walker(options, model);
  for (const citygml::CityObject* o : city->getRootCityObjects())
    if (o) walker.root(*o);

  model.stats.log_messages_suppressed = logger->count();
  if (logger->external_reference() > 0)
    model.stats.notes["libcitygml_external_reference_messages"] = logger->external_reference();
  if (logger->count() > 0)
    spdlog::info("{}: {} libcitygml messages suppressed ({} about core:externalReference), e.g. \"{}\"", name,
                 logger->count(), logger->external_reference(), logger->first());
  spdlog::info("{}: CityGML {}, {} buildings, {} polygons ({} duplicates, {} closure, {} degenerate skipped), CRS {} "
               "in {:.2f} s",
               name, info.citygml_version, model.stats.buildings, model.polygons.size(),
               model.stats.duplicates_skipped, model.stats.closure_skipped, model.stats.degenerate_skipped,
               model.crs.empty() ? "?" : model.crs, watch.seconds());
  return model;
}

CityModel read_citygml(const std::string& path, const ReaderOptions& options) {
  return read_citygml_string(read_model_file(path, options.max_file_mib), path, options);
}

}  // namespace georeg::model
