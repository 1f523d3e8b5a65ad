#include "georeg/model/cityjson_reader.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string_view>
#include <unordered_set>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/model/citygml_reader.h"
#include "georeg/model/model_crs.h"
#include "georeg/model/model_file.h"
#include "georeg/model/polygon_filter.h"

namespace georeg::model {
namespace {

using json = nlohmann::json;

// "line L, column C" of a 1-based byte position (nlohmann's parse_error::byte).
std::string line_column(std::string_view text, std::size_t byte, std::size_t first_line = 1) {
  const std::size_t pos = std::min(byte > 0 ? byte - 1 : 0, text.size());
  std::size_t line = first_line, col = 1;
  for (std::size_t i = 0; i < pos; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return InputError::line(line) + ", column " + std::to_string(col);
}

json parse_json(std::string_view text, const std::string& name, std::size_t first_line = 1) {
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    std::string what = e.what();  // "[json.exception.parse_error.101] parse error at line 1, column 2: ..."
    const std::size_t colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw InputError(name, line_column(text, e.byte, first_line), "malformed JSON: " + what);
  }
}

const char* kind(const json& j) { return j.type_name(); }

SurfaceType surface_type_of(const std::string& t) {
  if (t == "WallSurface") return SurfaceType::kWall;
  if (t == "RoofSurface" || t == "OuterCeilingSurface") return SurfaceType::kRoof;
  if (t == "GroundSurface" || t == "OuterFloorSurface") return SurfaceType::kGround;
  if (t == "ClosureSurface") return SurfaceType::kClosure;
  return SurfaceType::kOther;
}

bool is_building_type(const std::string& t) {
  return t == "Building" || t == "BuildingPart" || t == "BuildingInstallation";
}

struct Transform {
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d translate = Eigen::Vector3d::Zero();
};

// Reads one CityJSON document or CityJSONSeq line.
class Reader {
 public:
  Reader(const std::string& name, const ReaderOptions& options, CityModel& model)
      : name_(name), options_(options), model_(model) {}

  void set_location(std::string prefix) { prefix_ = std::move(prefix); }

  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw InputError(name_, prefix_ + InputError::field(field), message);
  }

  const json& member(const json& obj, const char* key, const std::string& field) const {
    auto it = obj.find(key);
    if (it == obj.end()) fail(field, std::string("missing member \"") + key + "\"");
    return *it;
  }

  double number(const json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, std::string("expected a number, got ") + kind(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(field, "expected a finite number");
    return v;
  }

  Eigen::Vector3d triple(const json& j, const std::string& field) const {
    if (!j.is_array() || j.size() != 3) fail(field, "expected an array of 3 numbers");
    return {number(j[0], field + "[0]"), number(j[1], field + "[1]"), number(j[2], field + "[2]")};
  }

  std::string version(const json& root) const {
    const json& v = member(root, "version", "version");
    if (!v.is_string()) fail("version", std::string("expected a string, got ") + kind(v));
    const std::string s = v.get<std::string>();
    if (s != "1.0" && s != "1.1" && s != "2.0") fail("version", "CityJSON version '" + s + "': expected 1.0, 1.1 or 2.0");
    return s;
  }

  void header(const json& root, const char* expected_type) {
    if (!root.is_object()) fail("", std::string("expected a JSON object, got ") + kind(root));
    const json& type = member(root, "type", "type");
    if (!type.is_string() || type.get<std::string>() != expected_type)
      fail("type", std::string("expected \"") + expected_type + "\"");
    version_ = version(root);
    auto t = root.find("transform");
    if (t != root.end()) {
      transform_.scale = triple(member(*t, "scale", "transform.scale"), "transform.scale");
      transform_.translate = triple(member(*t, "translate", "transform.translate"), "transform.translate");
      has_transform_ = true;
    } else if (version_ != "1.0") {
      ++model_.stats.notes["transform_missing"];  // mandatory since 1.1; read as raw coordinates
    }
    std::string crs;
    auto m = root.find("metadata");
    if (m != root.end() && m->is_object()) {
      auto r = m->find("referenceSystem");
      if (r != m->end()) {
        if (!r->is_string()) fail("metadata.referenceSystem", std::string("expected a string, got ") + kind(*r));
        crs = r->get<std::string>();
      }
    }
    set_model_crs(model_, crs, options_, name_);
  }

  std::vector<Eigen::Vector3d> vertices(const json& root) const {
    const json& vs = member(root, "vertices", "vertices");
    if (!vs.is_array()) fail("vertices", std::string("expected an array, got ") + kind(vs));
    std::vector<Eigen::Vector3d> out;
    out.reserve(vs.size());
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const std::string field = "vertices[" + std::to_string(i) + "]";
      const Eigen::Vector3d v = triple(vs[i], field);
      out.push_back(v.cwiseProduct(transform_.scale) + transform_.translate);  // CityJSON "transform"
    }
    return out;
  }

  void city_objects(const json& root, const std::vector<Eigen::Vector3d>& verts) {
    const json& objs = member(root, "CityObjects", "CityObjects");
    if (!objs.is_object()) fail("CityObjects", std::string("expected an object, got ") + kind(objs));
    for (auto it = objs.begin(); it != objs.end(); ++it) object(it.key(), it.value(), objs, verts);
  }

 private:
  void object(const std::string& id, const json& o, const json& all, const std::vector<Eigen::Vector3d>& verts) {
    const std::string field = "CityObjects." + id;
    if (!o.is_object()) fail(field, std::string("expected an object, got ") + kind(o));
    const json& type_j = member(o, "type", field + ".type");
    if (!type_j.is_string()) fail(field + ".type", "expected a string");
    const std::string type = type_j.get<std::string>();
    if (!is_building_type(type)) {
      ++model_.stats.notes["objects_skipped_" + type];
      return;
    }
    if (type == "Building")
      ++model_.stats.buildings;
    else
      ++model_.stats.notes[type == "BuildingPart" ? "building_parts" : "building_installations"];
    for (const char* rel : {"children", "parents"}) {
      auto r = o.find(rel);
      if (r == o.end()) continue;
      if (!r->is_array()) fail(field + "." + rel, "expected an array of object ids");
      for (const auto& ref : *r)
        if (!ref.is_string() || (!all.contains(ref.get<std::string>()) && !in_seq_))
          ++model_.stats.notes[std::string("dangling_") + rel];
    }
    auto g = o.find("geometry");
    if (g == o.end()) return;  // e.g. a Building whose geometry is in its BuildingParts
    if (!g->is_array()) fail(field + ".geometry", std::string("expected an array, got ") + kind(*g));

    // LoD selection: the highest LoD <= max_lod; all geometries of that LoD.
    double best = -1.0;
    std::vector<double> lods(g->size(), -1.0);
    for (std::size_t gi = 0; gi < g->size(); ++gi) {
      const json& geom = (*g)[gi];
      const std::string gf = field + ".geometry[" + std::to_string(gi) + "]";
      if (!geom.is_object()) fail(gf, std::string("expected an object, got ") + kind(geom));
      const json& gt = member(geom, "type", gf + ".type");
      if (!gt.is_string()) fail(gf + ".type", "expected a string");
      if (gt.get<std::string>() == "GeometryInstance") {
        ++model_.stats.notes["geometry_templates_ignored"];
        continue;
      }
      const json& lod = member(geom, "lod", gf + ".lod");
      double l = 0.0;
      if (lod.is_string()) {
        const std::string s = lod.get<std::string>();
        char* end = nullptr;
        l = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(l)) fail(gf + ".lod", "expected a LoD like \"2.2\"");
      } else {
        l = number(lod, gf + ".lod");
      }
      lods[gi] = l;
      if (l <= options_.max_lod) best = std::max(best, l);
    }
    for (std::size_t gi = 0; gi < g->size(); ++gi) {
      if (lods[gi] < 0.0) continue;
      if (lods[gi] != best) {
        ++model_.stats.notes["geometries_of_other_lod_skipped"];
        continue;
      }
      geometry(id, gi, (*g)[gi], field + ".geometry[" + std::to_string(gi) + "]", verts);
    }
  }

  void geometry(const std::string& id, std::size_t gi, const json& geom, const std::string& field,
                const std::vector<Eigen::Vector3d>& verts) {
    const std::string type = geom["type"].get<std::string>();
    int depth = 0;  // array levels above a surface: MultiSurface 0, Solid 1 (shells), MultiSolid 2
    if (type == "MultiSurface" || type == "CompositeSurface")
      depth = 0;
    else if (type == "Solid")
      depth = 1;
    else if (type == "MultiSolid" || type == "CompositeSolid")
      depth = 2;
    else if (type == "MultiPoint" || type == "MultiLineString") {
      ++model_.stats.notes["non_surface_geometries_ignored"];
      return;
    } else {
      fail(field + ".type", "geometry type '" + type +
                                "': expected MultiSurface, CompositeSurface, Solid, MultiSolid, CompositeSolid, "
                                "MultiPoint, MultiLineString or GeometryInstance");
    }
    // semantics: "surfaces" (each with a "type") and "values" nested like the
    // boundaries down to one index (or null) per surface.
    std::vector<SurfaceType> semantic;
    const json* values = nullptr;
    auto s = geom.find("semantics");
    if (s != geom.end() && !s->is_null()) {
      const json& surfaces = member(*s, "surfaces", field + ".semantics.surfaces");
      if (!surfaces.is_array()) fail(field + ".semantics.surfaces", "expected an array");
      for (std::size_t k = 0; k < surfaces.size(); ++k) {
        const std::string sf = field + ".semantics.surfaces[" + std::to_string(k) + "]";
        if (!surfaces[k].is_object()) fail(sf, "expected an object");
        const json& st = member(surfaces[k], "type", sf + ".type");
        if (!st.is_string()) fail(sf + ".type", "expected a string");
        semantic.push_back(surface_type_of(st.get<std::string>()));
      }
      values = &member(*s, "values", field + ".semantics.values");
    }
    const json& boundaries = member(geom, "boundaries", field + ".boundaries");
    std::size_t si = 0;
    walk(boundaries, values, depth, field + ".boundaries", field + ".semantics.values", id, gi, si, semantic, verts);
  }

  void walk(const json& b, const json* values, int depth, const std::string& field, const std::string& vfield,
            const std::string& id, std::size_t gi, std::size_t& si, const std::vector<SurfaceType>& semantic,
            const std::vector<Eigen::Vector3d>& verts) {
    if (!b.is_array()) fail(field, std::string("expected an array, got ") + kind(b));
    if (values && !values->is_null() && !values->is_array())
      fail(vfield, std::string("expected an array or null, got ") + kind(*values));
    if (values && values->is_array() && values->size() != b.size())
      fail(vfield, "has " + std::to_string(values->size()) + " entries: expected " + std::to_string(b.size()) +
                       " (one per entry of the boundaries)");
    for (std::size_t k = 0; k < b.size(); ++k) {
      const std::string f = field + "[" + std::to_string(k) + "]";
      const std::string vf = vfield + "[" + std::to_string(k) + "]";
      const json* v = values && values->is_array() ? &(*values)[k] : nullptr;
      if (depth > 0) {
        walk(b[k], v, depth - 1, f, vf, id, gi, si, semantic, verts);
        continue;
      }
      SurfaceType type = SurfaceType::kOther;
      if (v && !v->is_null()) {
        if (!v->is_number_unsigned() || v->get<std::size_t>() >= semantic.size())
          fail(vf, "expected null or an index < " + std::to_string(semantic.size()) + " into semantics.surfaces");
        type = semantic[v->get<std::size_t>()];
      }
      surface(b[k], f, id + "/" + std::to_string(gi) + "/" + std::to_string(si++), id, type, verts);
    }
  }

  void surface(const json& rings, const std::string& field, std::string pid, const std::string& building,
               SurfaceType type, const std::vector<Eigen::Vector3d>& verts) {
    if (!rings.is_array()) fail(field, std::string("expected an array of rings, got ") + kind(rings));
    Polygon p;
    p.id = std::move(pid);
    p.building = building;
    p.type = type;
    for (std::size_t r = 0; r < rings.size(); ++r) {
      const std::string rf = field + "[" + std::to_string(r) + "]";
      if (!rings[r].is_array()) fail(rf, std::string("expected an array of vertex indices, got ") + kind(rings[r]));
      std::vector<Eigen::Vector3d> ring;
      ring.reserve(rings[r].size());
      for (std::size_t k = 0; k < rings[r].size(); ++k) {
        const json& idx = rings[r][k];
        if (!idx.is_number_unsigned() || idx.get<std::uint64_t>() >= verts.size())
          fail(rf + "[" + std::to_string(k) + "]",
               "expected a vertex index < " + std::to_string(verts.size()) + " (the number of vertices)");
        ring.push_back(verts[idx.get<std::size_t>()]);
      }
      p.rings.push_back(std::move(ring));
    }
    if (!seen_ids_.insert(p.id).second) {
      ++model_.stats.duplicates_skipped;
      return;
    }
    keep_polygon(std::move(p), options_, model_);
  }

 public:
  bool in_seq_ = false;
  bool has_transform_ = false;
  std::string version_;

 private:
  const std::string& name_;
  const ReaderOptions& options_;
  CityModel& model_;
  std::string prefix_;
  Transform transform_;
  std::unordered_set<std::string> seen_ids_;
};

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The first non-blank line, if it is a complete JSON object of type
// "CityJSON" and more lines follow: the CityJSONSeq header.
bool looks_like_seq(const std::string& text, std::size_t* header_end) {
  const std::size_t nl = text.find('\n');
  if (nl == std::string::npos) return false;
  if (text.find_first_not_of(" \t\r\n", nl) == std::string::npos) return false;
  const std::string_view first(text.data(), nl);
  if (!json::accept(first.begin(), first.end())) return false;
  *header_end = nl;
  return true;
}

}  // namespace

CityModel read_cityjson_string(const std::string& text, const std::string& name, const ReaderOptions& options) {
  Stopwatch watch;
  CityModel model;
  Reader reader(name, options, model);
  std::size_t header_end = 0;
  if (!looks_like_seq(text, &header_end)) {
    const json root = parse_json(text, name);
    reader.header(root, "CityJSON");
    const auto verts = reader.vertices(root);
    reader.city_objects(root, verts);
  } else {
    // CityJSONSeq: a CityJSON header line, then one CityJSONFeature per line
    // with its own vertices (sharing the header's transform).
    reader.in_seq_ = true;
    reader.set_location(InputError::line(1) + ", ");
    reader.header(parse_json(std::string_view(text.data(), header_end), name, 1), "CityJSON");
    std::size_t line = 1, pos = header_end + 1;
    while (pos < text.size()) {
      ++line;
      std::size_t end = text.find('\n', pos);
      if (end == std::string::npos) end = text.size();
      const std::string_view l(text.data() + pos, end - pos);
      pos = end + 1;
      if (l.find_first_not_of(" \t\r") == std::string_view::npos) continue;
      reader.set_location(InputError::line(line) + ", ");
      const json feature = parse_json(l, name, line);
      if (!feature.is_object() || !feature.contains("type") || feature["type"] != "CityJSONFeature")
        reader.fail("type", "expected a CityJSONFeature object on every line after the header");
      const auto verts = reader.vertices(feature);
      reader.city_objects(feature, verts);
      ++model.stats.notes["cityjsonseq_features"];
    }
  }
  spdlog::info("{}: CityJSON {}{}, {} buildings, {} polygons ({} duplicates, {} closure, {} degenerate skipped), "
               "CRS {} in {:.2f} s",
               name, reader.version_, reader.in_seq_ ? " (CityJSONSeq)" : "", model.stats.buildings,
               model.polygons.size(), model.stats.duplicates_skipped, model.stats.closure_skipped,
               model.stats.degenerate_skipped, model.crs.empty() ? "?" : model.crs, watch.seconds());
  return model;
}

CityModel read_cityjson(const std::string& path, const ReaderOptions& options) {
  return read_cityjson_string(read_model_file(path, options.max_file_mib), path, options);
}

CityModel read_city_model(const std::string& path, const ReaderOptions& options) {
  const std::string suffix = lower_suffix(path);
  if (ends_with(suffix, ".gml") || ends_with(suffix, ".xml") || ends_with(suffix, ".citygml"))
    return read_citygml(path, options);
  if (ends_with(suffix, ".json") || ends_with(suffix, ".jsonl") || ends_with(suffix, ".cityjson"))
    return read_cityjson(path, options);
  const std::string text = read_model_file(path, options.max_file_mib);
  const std::size_t first = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (first != std::string::npos && text[first] == '<') return read_citygml_string(text, path, options);
  if (first != std::string::npos && text[first] == '{') return read_cityjson_string(text, path, options);
  throw InputError(path, InputError::byte(first == std::string::npos ? 0 : first),
                   "neither CityGML (.gml, starts with '<') nor CityJSON (.json/.jsonl, starts with '{')");
}

}  // namespace georeg::model
