#include "regolith/model/eq12_duration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/reference_eq12.h"
#include "regolith/model/eq12_closed_form.h"

namespace regolith::model {
namespace {

const ScaledDrag kPaperFit{4.07, 1.66, 0.4};

TEST(Eq12Duration, MatchesHighPrecisionReferenceAtPaperFit) {
  for (double fr : {0.0, 0.5, 1.0, 1.5, 1.6, 2.0, 3.0, 6.0, 10.0, 15.0}) {
    const double ref = test::reference_duration(kPaperFit, fr);
    EXPECT_NEAR(duration_scaled(kPaperFit, fr) / ref, 1.0, 1e-10) << "Fr " << fr;   // the design target: 1e-10 relative
  }
}

TEST(Eq12Duration, WeakInertialDrag) {
  for (double H : {1e-8, 1e-5, 1e-2}) {
    const ScaledDrag d{4.07, H, 0.4};
    for (double fr : {0.0, 1.0, 3.0, 10.0}) {
      const double ref = test::reference_duration(d, fr);
      EXPECT_NEAR(duration_scaled(d, fr) / ref, 1.0, 1e-10) << "H " << H << " Fr " << fr;
    }
  }
}

TEST(Eq12Duration, ConstantFrictionLimitIsClarkBehringer) {
  // Z1 -> 0: the whole path has constant friction; t = atan(v sqrt(H/(F-1))) / sqrt(H (F-1)).
  const ScaledDrag d{4.07, 1.66, 1e-9};
  const double fr = 3.0;
  const double expected = std::atan(fr * std::sqrt(d.H / (d.F - 1))) / std::sqrt(d.H * (d.F - 1));
  EXPECT_NEAR(duration_scaled(d, fr), expected, 1e-7);   // Z1 = 1e-9 shifts t by O(Z1 / v)
}

TEST(Eq12Duration, VstarEndPrecedesStop) {
  for (double fr : {0.0, 0.5, 2.0, 6.0}) {
    const double t = duration_scaled(kPaperFit, fr);
    const double tv = duration_vstar_scaled(kPaperFit, fr);
    EXPECT_LT(tv, t);
    EXPECT_GT(tv, 0.5 * t);   // the slow tail below v* = 1e-2 is short for this law
  }
}

TEST(Eq12Duration, VstarInConstantFrictionPhaseHasClosedForm) {
  // Regime II: time from v* to rest is atan(v* s) / sqrt(H (F-1)), s = sqrt(H/(F-1)).
  const double fr = 6.0;
  const double s = std::sqrt(kPaperFit.H / (kPaperFit.F - 1));
  const double tail = std::atan(1e-2 * s) / std::sqrt(kPaperFit.H * (kPaperFit.F - 1));
  EXPECT_NEAR(duration_scaled(kPaperFit, fr) - duration_vstar_scaled(kPaperFit, fr), tail, 1e-12);
}

TEST(Eq12Duration, NoArrestIsInfinite) {
  EXPECT_TRUE(std::isinf(duration_scaled({0.5, 1.0, 0.4}, 1.0)));
  EXPECT_TRUE(std::isinf(duration_vstar_scaled({0.5, 1.0, 0.4}, 1.0)));
}

}  // namespace
}  // namespace regolith::model
