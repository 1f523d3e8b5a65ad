// Shared real test files of the model tests (../shared/data, never copied).
#pragma once

#include <string>

namespace georeg::model::test {

inline const std::string kData = GEOREG_SHARED_DATA_DIR;
/// KIT's FZK-Haus, CityGML 2.0 LoD2 (one building, every surface type).
inline const std::string kFzk = kData + "/citygml/FZK-Haus-LoD2-KIT-IAI-KHH-B36-V1.gml";

}  // namespace georeg::model::test
