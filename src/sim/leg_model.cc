#include "sim/leg_model.h"

#include <cmath>

namespace hrlq {
namespace {
constexpr double kQuarterPi = M_PI / 4;
constexpr double kOffset = 1.5;  // keeps the default stance away from the singularity
double SwingSign(int i) { return ((i % 2 == 0) ? 1.0 : -1.0) * (i >= 4 ? -1.0 : 1.0); }
}  // namespace

Vec8 LegToMotorAngles(const LegPose& legs) {
  Vec8 a;
  for (int i = 0; i < 8; ++i) {
    const int l = i / 2;
    a[i] = M_PI - kQuarterPi * (legs.extension[l] + kOffset) + SwingSign(i) * kQuarterPi * legs.swing[l];
  }
  return a;
}

LegPose MotorAnglesToLeg(const Vec8& a) {
  LegPose p;
  for (int l = 0; l < 4; ++l) {
    const double even = a[2 * l], odd = a[2 * l + 1];
    const double s = SwingSign(2 * l);
    p.swing[l] = (even - odd) / (2 * s * kQuarterPi);
    p.extension[l] = (2 * M_PI - (even + odd)) / (2 * kQuarterPi) - kOffset;
  }
  return p;
}

}  // namespace hrlq
