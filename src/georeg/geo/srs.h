#pragma once
// srsName / referenceSystem parsing: the CRS names found in CityGML, CityJSON,
// GeoTIFF and user configuration, reduced to EPSG codes ([P] III-C: the model's
// projected CRS is the world frame).
#include <string>

namespace georeg::geo {

/// A CRS name reduced to a horizontal (projected or geographic) EPSG code and
/// an optional vertical (height) EPSG code.
struct SrsInfo {
  int horizontal_epsg = 0;   ///< e.g. 25832 (ETRS89 / UTM 32N)
  int vertical_epsg = 0;     ///< e.g. 7837 (DHHN2016 height); 0 if none is named
  std::string vertical_name; ///< e.g. "DHHN2016"; empty if none
  std::string geoid_name;    ///< geoid model named by the srsName (AdV "*GCG2016"), else empty
  std::string normalized;    ///< horizontal CRS as "EPSG:25832"
  std::string original;      ///< the input, verbatim

  bool has_vertical() const { return vertical_epsg != 0; }
  /// "EPSG:25832+7837" when a vertical CRS is named, else `normalized`
  /// (the form proj_create() accepts for a compound CRS).
  std::string compound() const;
};

/// Parses the forms found in real files (case-insensitive scheme/authority):
///   EPSG:25832                                  (also "EPSG::25832", "EPSG:25832+7837")
///   urn:ogc:def:crs:EPSG::25832                 (also urn:x-ogc:..., versioned EPSG:6.12:25832)
///   urn:ogc:def:crs,crs:EPSG::25832,crs:EPSG::7837   (OGC compound URN)
///   http(s)://www.opengis.net/def/crs/EPSG/0/7415    (CityJSON referenceSystem)
///   http://www.opengis.net/def/crs-compound?1=<url>&2=<url>
///   urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016  (AdV; ETRS89_UTM32/33,
///       DE_DHDN_3GK2..5, heights DE_DHHN2016_NH, DE_DHHN92_NH, DE_DHHN85_NN,
///       DE_DHSN82_HN; trailing geoid name kept in geoid_name)
/// An EPSG code that is itself compound (e.g. 7415 = Amersfoort / RD New + NAP
/// height) is split into its horizontal and vertical parts with PROJ's database.
/// Every code is checked against PROJ's EPSG database.
/// Throws georeg::InputError(source, "field 'srsName'", ...) naming the input
/// and the accepted forms for anything else (empty, unknown authority, unknown
/// EPSG code, two horizontal CRSs, a vertical CRS alone, trailing garbage).
SrsInfo parse_srs_name(const std::string& srs_name, const std::string& source = "srsName");

}  // namespace georeg::geo
