#include "georeg/model/city_model.h"

namespace georeg::model {

const char* surface_type_name(SurfaceType t) {
  switch (t) {
    case SurfaceType::kWall: return "wall";
    case SurfaceType::kRoof: return "roof";
    case SurfaceType::kGround: return "ground";
    case SurfaceType::kClosure: return "closure";
    case SurfaceType::kOther: return "other";
  }
  return "invalid";
}

}  // namespace georeg::model
