#include "georeg/geo/wkt.h"

#include "georeg/common/error.h"
#include "georeg/geo/proj_handle.h"
#include "georeg/geo/srs.h"

namespace georeg::geo {
namespace {

PJ_WKT_TYPE wkt_type(WktFlavor f) {
  switch (f) {
    case WktFlavor::kWkt1Gdal: return PJ_WKT1_GDAL;
    case WktFlavor::kWkt1Esri: return PJ_WKT1_ESRI;
    case WktFlavor::kWkt2: return PJ_WKT2_2019;
  }
  return PJ_WKT1_GDAL;
}

std::string to_wkt(PJ_CONTEXT* ctx, const PJ* crs, WktFlavor flavor, const std::string& what) {
  const char* options[] = {"MULTILINE=NO", nullptr};
  const char* wkt = proj_as_wkt(ctx, crs, wkt_type(flavor), options);
  if (!wkt)
    throw InputError(what, InputError::field("crs"),
                     "PROJ cannot express this CRS in the requested WKT flavour (" +
                         detail::last_error(ctx) + ")");
  return wkt;
}

}  // namespace

std::string epsg_to_wkt(int epsg, WktFlavor flavor) {
  PJ_CONTEXT* ctx = detail::thread_context();
  const detail::PjPtr crs = epsg > 0 ? detail::epsg_crs(ctx, epsg) : nullptr;
  if (!crs)
    throw InputError("EPSG:" + std::to_string(epsg), InputError::field("epsg"),
                     "expected a CRS code of PROJ's EPSG database");
  return to_wkt(ctx, crs.get(), flavor, "EPSG:" + std::to_string(epsg));
}

std::string crs_to_wkt(const std::string& srs_name, WktFlavor flavor) {
  const SrsInfo srs = parse_srs_name(srs_name);
  PJ_CONTEXT* ctx = detail::thread_context();
  const std::string def = srs.compound();
  const detail::PjPtr crs(proj_create(ctx, def.c_str()));
  if (!crs)
    throw InputError(srs_name, InputError::field("crs"),
                     "PROJ cannot build " + def + " (" + detail::last_error(ctx) + ")");
  return to_wkt(ctx, crs.get(), flavor, srs_name);
}

}  // namespace georeg::geo
