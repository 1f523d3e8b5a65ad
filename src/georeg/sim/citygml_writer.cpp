// CityGML 2.0 LoD2 writer.
#include "georeg/sim/citygml_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "georeg/common/markup.h"

namespace georeg::sim {
namespace {

/// gml:id must be an XML NCName: letters, digits, '_', '-', '.'; not starting with a digit.
std::string ncname(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
  if (o.empty() || std::isdigit(static_cast<unsigned char>(o[0])) || o[0] == '-' || o[0] == '.') o.insert(0, "id_");
  return o;
}

class Coord {
 public:
  explicit Coord(int precision_mm) : step_(std::max(1, precision_mm) * 1e-3) {}
  void put(std::ostream& out, double v) const {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.3f", std::round(v / step_) * step_);
    out << buf;
  }

 private:
  double step_;
};

void write_ring(std::ostream& out, const std::vector<Eigen::Vector3d>& ring, const Coord& c) {
  out << "<gml:LinearRing><gml:posList srsDimension=\"3\">";
  for (std::size_t i = 0; i <= ring.size(); ++i) {
    const Eigen::Vector3d& p = ring[i % ring.size()];  // closed: the first vertex again
    if (i) out << ' ';
    c.put(out, p.x());
    out << ' ';
    c.put(out, p.y());
    out << ' ';
    c.put(out, p.z());
  }
  out << "</gml:posList></gml:LinearRing>";
}

void write_polygon(std::ostream& out, const model::Polygon& p, const std::string& id, const Coord& c) {
  out << "<gml:Polygon gml:id=\"" << markup_escape(id) << "\"><gml:exterior>";
  write_ring(out, p.rings[0], c);
  out << "</gml:exterior>";
  for (std::size_t r = 1; r < p.rings.size(); ++r) {
    out << "<gml:interior>";
    write_ring(out, p.rings[r], c);
    out << "</gml:interior>";
  }
  out << "</gml:Polygon>";
}

}  // namespace

std::string citygml_string(const std::vector<model::Polygon>& polygons, const std::string& crs,
                           const CityGmlWriterOptions& options) {
  const Coord coord(options.precision_mm);
  // Buildings in order of first appearance; polygon ids made unique and valid.
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::pair<const model::Polygon*, std::string>>> by_building;
  std::map<std::string, int> used;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& p : polygons) {
    if (p.rings.empty() || p.rings[0].size() < 3) continue;
    const std::string b = p.building.empty() ? std::string("building") : p.building;
    if (!by_building.count(b)) order.push_back(b);
    std::string id = ncname(p.id.empty() ? b + "_p" + std::to_string(by_building[b].size()) : p.id);
    if (const int seen = used[id]++; seen > 0) id.append("_").append(std::to_string(seen));
    by_building[b].push_back({&p, id});
    for (const auto& r : p.rings)
      for (const auto& v : r) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
  }
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<core:CityModel xmlns:core=\"http://www.opengis.net/citygml/2.0\" "
         "xmlns:bldg=\"http://www.opengis.net/citygml/building/2.0\" xmlns:gml=\"http://www.opengis.net/gml\" "
         "xmlns:xlink=\"http://www.w3.org/1999/xlink\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:schemaLocation=\"http://www.opengis.net/citygml/building/2.0 "
         "http://schemas.opengis.net/citygml/building/2.0/building.xsd\">\n"
         "<gml:name>georeg simulated city</gml:name>\n";
  if (!order.empty()) {
    out << "<gml:boundedBy><gml:Envelope srsName=\"" << markup_escape(crs) << "\" srsDimension=\"3\"><gml:lowerCorner>";
    coord.put(out, lo.x()); out << ' '; coord.put(out, lo.y()); out << ' '; coord.put(out, lo.z());
    out << "</gml:lowerCorner><gml:upperCorner>";
    coord.put(out, hi.x()); out << ' '; coord.put(out, hi.y()); out << ' '; coord.put(out, hi.z());
    out << "</gml:upperCorner></gml:Envelope></gml:boundedBy>\n";
  }
  for (const std::string& b : order) {
    const auto& polys = by_building[b];
    double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
    for (const auto& [p, id] : polys)
      for (const auto& v : p->rings[0]) {
        zmin = std::min(zmin, v.z());
        zmax = std::max(zmax, v.z());
      }
    out << "<core:cityObjectMember><bldg:Building gml:id=\"" << markup_escape(ncname(b)) << "\">\n";
    out << "<bldg:measuredHeight uom=\"m\">";
    coord.put(out, zmax - zmin);
    out << "</bldg:measuredHeight>\n";
    if (options.write_solid) {
      out << "<bldg:lod2Solid><gml:Solid><gml:exterior><gml:CompositeSurface>";
      for (const auto& [p, id] : polys)
        if (p->type != model::SurfaceType::kOther) out << "<gml:surfaceMember xlink:href=\"#" << markup_escape(id) << "\"/>";
      out << "</gml:CompositeSurface></gml:exterior></gml:Solid></bldg:lod2Solid>\n";
    }
    bool any_other = false;
    for (const auto& [p, id] : polys) any_other |= p->type == model::SurfaceType::kOther;
    if (any_other) {
      out << "<bldg:lod2MultiSurface><gml:MultiSurface>";
      for (const auto& [p, id] : polys)
        if (p->type == model::SurfaceType::kOther) {
          out << "<gml:surfaceMember>";
          write_polygon(out, *p, id, coord);
          out << "</gml:surfaceMember>";
        }
      out << "</gml:MultiSurface></bldg:lod2MultiSurface>\n";
    }
    for (const auto& [p, id] : polys) {
      const char* tag = nullptr;
      switch (p->type) {
        case model::SurfaceType::kWall: tag = "bldg:WallSurface"; break;
        case model::SurfaceType::kRoof: tag = "bldg:RoofSurface"; break;
        case model::SurfaceType::kGround: tag = "bldg:GroundSurface"; break;
        case model::SurfaceType::kClosure: tag = "bldg:ClosureSurface"; break;
        case model::SurfaceType::kOther: continue;
      }
      out << "<bldg:boundedBy><" << tag << " gml:id=\"" << markup_escape(id) << "_surface\"><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember>";
      write_polygon(out, *p, id, coord);
      out << "</gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface></" << tag << "></bldg:boundedBy>\n";
    }
    out << "</bldg:Building></core:cityObjectMember>\n";
  }
  out << "</core:CityModel>\n";
  return out.str();
}

void write_citygml(const std::string& path, const std::vector<model::Polygon>& polygons, const std::string& crs,
                   const CityGmlWriterOptions& options) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write CityGML file " + path);
  f << citygml_string(polygons, crs, options);
  if (!f) throw std::runtime_error("error writing CityGML file " + path);
}

}  // namespace georeg::sim
