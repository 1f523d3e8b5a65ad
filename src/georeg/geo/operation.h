#pragma once
// What PROJ would do between two CRSs, so that callers can inspect and refuse
// "ballpark" operations (PROJ's silent fallbacks that ignore a datum shift or
// set H = h for heights).
#include <string>
#include <vector>

namespace georeg::geo {

struct OperationInfo {
  std::string name;          ///< PROJ's operation name, e.g. "Inverse of ETRS89 to WGS 84 (1) + UTM zone 32N"
  double accuracy_m = -1.0;  ///< stated accuracy [m]; -1 = unknown
  bool ballpark = false;     ///< contains a ballpark transformation
  bool instantiable = false; ///< every grid it needs is available
  std::string proj_string;   ///< the pipeline ("" when not instantiable)
};

/// Candidate operations from `source` to `target` (any proj_create() CRS
/// string, e.g. "EPSG:4979", "EPSG:25832+7837"), best first as PROJ sorts
/// them, ballpark ones and ones with missing grids included (network off).
/// Throws InputError (field 'crs') for an unknown CRS.
std::vector<OperationInfo> list_operations(const std::string& source, const std::string& target);

/// The best candidate that is instantiable and not ballpark. Throws
/// InputError naming both CRSs and what PROJ offered when there is none.
OperationInfo best_exact_operation(const std::string& source, const std::string& target);

}  // namespace georeg::geo
