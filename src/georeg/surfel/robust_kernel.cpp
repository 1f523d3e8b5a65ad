#include "georeg/surfel/robust_kernel.h"

#include <cmath>

namespace georeg::surfel {

double robust_rho(const RobustKernelConfig& k, double s) {
  const double k2 = k.scale * k.scale;
  switch (k.type) {
    case RobustKernelType::kNone:
      return s;
    case RobustKernelType::kHuber:
      return s <= k2 ? s : 2.0 * k.scale * std::sqrt(s) - k2;
    case RobustKernelType::kCauchy:
      return k2 * std::log1p(s / k2);
    case RobustKernelType::kTukey: {
      if (s >= k2) return k2 / 3.0;
      const double a = 1.0 - s / k2;
      return k2 / 3.0 * (1.0 - a * a * a);
    }
  }
  return s;
}

double robust_weight(const RobustKernelConfig& k, double s) {
  const double k2 = k.scale * k.scale;
  switch (k.type) {
    case RobustKernelType::kNone:
      return 1.0;
    case RobustKernelType::kHuber:
      return s <= k2 ? 1.0 : k.scale / std::sqrt(s);
    case RobustKernelType::kCauchy:
      return 1.0 / (1.0 + s / k2);
    case RobustKernelType::kTukey: {
      if (s >= k2) return 0.0;
      const double a = 1.0 - s / k2;
      return a * a;
    }
  }
  return 1.0;
}

}  // namespace georeg::surfel
