#include "georeg/filter/evaluation.h"

#include <stdexcept>
#include <string>

namespace georeg::filter {

double KeepScore::precision() const {
  const std::size_t k = true_positive + false_positive;
  return k == 0 ? 1.0 : static_cast<double>(true_positive) / static_cast<double>(k);
}

double KeepScore::recall() const {
  const std::size_t p = true_positive + false_negative;
  return p == 0 ? 1.0 : static_cast<double>(true_positive) / static_cast<double>(p);
}

KeepScore& KeepScore::operator+=(const KeepScore& o) {
  true_positive += o.true_positive;
  false_positive += o.false_positive;
  false_negative += o.false_negative;
  true_negative += o.true_negative;
  unlabelled += o.unlabelled;
  for (std::size_t l = 0; l < total.size(); ++l) {
    total[l] += o.total[l];
    kept[l] += o.kept[l];
  }
  return *this;
}

KeepScore score_keep_mask(const std::vector<std::uint8_t>& mask, const std::vector<std::uint8_t>& reference,
                          const FilterConfig& config) {
  if (mask.size() != reference.size())
    throw std::invalid_argument("filter::score_keep_mask: mask has " + std::to_string(mask.size()) +
                                " entries, reference " + std::to_string(reference.size()));
  KeepScore s;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const std::uint8_t l = reference[i];
    if (l == static_cast<std::uint8_t>(sensors::Label::kUnknown) || l >= sensors::kNumLabels) {
      ++s.unlabelled;
      continue;
    }
    const bool positive = (config.keep_ground && l == static_cast<std::uint8_t>(sensors::Label::kGround)) ||
                          (config.keep_building && l == static_cast<std::uint8_t>(sensors::Label::kBuilding));
    const bool k = mask[i] != 0;
    ++s.total[l];
    s.kept[l] += k ? 1 : 0;
    if (k && positive) ++s.true_positive;
    else if (k) ++s.false_positive;
    else if (positive) ++s.false_negative;
    else ++s.true_negative;
  }
  return s;
}

}  // namespace georeg::filter
