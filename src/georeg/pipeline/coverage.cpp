#include "georeg/pipeline/coverage.h"

#include <cstdio>

#include "georeg/common/error.h"

namespace georeg::pipeline {

Coverage model_coverage(const std::vector<Eigen::Vector3d>& fixes, const Eigen::AlignedBox3d& b,
                        const CoverageConfig& cfg) {
  Coverage c;
  const Eigen::Vector2d lo = b.min().head<2>().array() - cfg.margin_m, hi = b.max().head<2>().array() + cfg.margin_m;
  for (const auto& p : fixes) {
    if (!p.allFinite()) continue;
    ++c.fixes;
    c.inside += (p.head<2>().array() >= lo.array()).all() && (p.head<2>().array() <= hi.array()).all();
  }
  return c;
}

std::string require_coverage(const Coverage& c, const Eigen::AlignedBox3d& b, const CoverageConfig& cfg,
                             const std::string& model_name) {
  char buf[512];
  if (c.fixes == 0)
    throw InputError(model_name, InputError::field("extent"), "expected GNSS fixes to check the model's coverage; the dataset has none");
  std::snprintf(buf, sizeof buf,
                "%zu of %zu GNSS fixes (%.1f %%) lie over the model's extent x %.1f .. %.1f, y %.1f .. %.1f (map "
                "frame, grown by %.0f m)",
                c.inside, c.fixes, 100.0 * c.fraction(), b.min().x(), b.max().x(), b.min().y(), b.max().y(),
                cfg.margin_m);
  if (c.fraction() < cfg.min_fraction)
    throw InputError(model_name, InputError::field("extent"),
                     std::string("expected a model that covers the flight: only ") + buf +
                         "; is it the right tile / CRS?");
  if (c.fraction() < cfg.warn_fraction) return std::string("the model covers only part of the flight: ") + buf;
  return {};
}

}  // namespace georeg::pipeline
