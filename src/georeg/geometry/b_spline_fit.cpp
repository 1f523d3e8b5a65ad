#include <stdexcept>

#include "georeg/geometry/b_spline.h"

namespace georeg::geometry {

SplineFitResult fit_spline(std::span<const PoseSample>, const SplineFitConfig&, const std::string&) {
  throw std::logic_error("fit_spline: being implemented");
}

}  // namespace georeg::geometry
