#include "rhp/core/fixed.h"

#include <cmath>

namespace rhp {

Fixed Fixed::from_double(double value) {
  if (std::isnan(value)) return Fixed();
  const double scaled = std::nearbyint(value * kOne);
  if (scaled >= static_cast<double>(std::numeric_limits<std::int32_t>::max())) return max();
  if (scaled <= static_cast<double>(std::numeric_limits<std::int32_t>::min())) return min();
  return Fixed(static_cast<std::int32_t>(scaled));
}

}  // namespace rhp
