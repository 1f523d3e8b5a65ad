#pragma once
// Precision and recall of a keep mask against reference labels (simulated
// truth): positive = a point whose reference label is kept by the config
// (ground and/or building).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "georeg/filter/filter_config.h"
#include "georeg/sensors/point_cloud.h"

namespace georeg::filter {

struct KeepScore {
  std::size_t true_positive = 0;   ///< kept, reference ground/building
  std::size_t false_positive = 0;  ///< kept, reference clutter
  std::size_t false_negative = 0;  ///< dropped, reference ground/building
  std::size_t true_negative = 0;   ///< dropped, reference clutter
  std::size_t unlabelled = 0;      ///< reference kUnknown: not scored
  std::array<std::size_t, sensors::kNumLabels> total{};  ///< scored points per reference label
  std::array<std::size_t, sensors::kNumLabels> kept{};   ///< of those, kept

  /// TP / (TP + FP); 1 when nothing was kept.
  double precision() const;
  /// TP / (TP + FN); 1 when there is no positive.
  double recall() const;
  KeepScore& operator+=(const KeepScore& o);
};

/// Scores `mask` against `reference` labels (same size, else std::invalid_argument).
KeepScore score_keep_mask(const std::vector<std::uint8_t>& mask, const std::vector<std::uint8_t>& reference,
                          const FilterConfig& config);

}  // namespace georeg::filter
