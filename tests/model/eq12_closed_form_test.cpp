#include "regolith/model/eq12_closed_form.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "model/reference_eq12.h"

namespace regolith::model {
namespace {

const ScaledDrag kPaperFit{4.07, 1.66, 0.4};   // 1 kg, 10 cm sphere on glass beads (Sect. 3.1)

TEST(Eq12ClosedForm, TransitionFroudeOfPaperFit) {
  // MODEL-NOTES: Eq. 9 with the published fit gives 1.5686 (the paper rounds to 1.5).
  EXPECT_NEAR(fr_transition(kPaperFit), 1.5686, 5e-5);   // 5 printed digits
}

TEST(Eq12ClosedForm, DepthIsContinuousAtTransition) {
  const double frt = fr_transition(kPaperFit);
  EXPECT_NEAR(depth_scaled(kPaperFit, frt), kPaperFit.Z1, 1e-12);   // both branches meet at Z1
  EXPECT_EQ(regime_of(kPaperFit, 0.99 * frt), Regime::I);
  EXPECT_EQ(regime_of(kPaperFit, 1.01 * frt), Regime::II);
}

TEST(Eq12ClosedForm, CorrectedEquation5ReturnsZ1) {
  const double zo = depth_scaled(kPaperFit, 0.0);
  EXPECT_NEAR(z1_from_sinkage_scaled(kPaperFit.F, kPaperFit.H, zo), kPaperFit.Z1, 1e-12);
}

TEST(Eq12ClosedForm, InertialCrossoverAtTransitionIsAboutHalfTheDepth) {
  // Paper Sect. 3.2 / Fig. 6: z_h / z_stop ~ 0.5 at Fr_t.
  const double frt = fr_transition(kPaperFit);
  const double ratio = inertial_crossover_depth_scaled(kPaperFit, frt) / depth_scaled(kPaperFit, frt);
  EXPECT_NEAR(ratio, 0.5, 0.05);   // read off the paper's figure
}

TEST(Eq12ClosedForm, NoArrestWhenFrictionBelowWeight) {
  const ScaledDrag weak{0.9, 1.0, 0.4};
  EXPECT_EQ(regime_of(weak, 3.0), Regime::no_arrest);
  EXPECT_TRUE(std::isinf(depth_scaled(weak, 3.0)));
  EXPECT_EQ(fr_transition(weak), 0.0);
}

TEST(Eq12ClosedForm, NegativeBracketMeansRegimeTwoFromRest) {
  // F slightly above 1 with a short Z1: even Fr = 0 passes Z1.
  const ScaledDrag d{1.2, 0.5, 0.1};
  EXPECT_EQ(fr_transition(d), 0.0);
  EXPECT_EQ(regime_of(d, 0.0), Regime::II);
}

TEST(Eq12ClosedForm, TransitionBeyondDoubleRangeIsInfinityWithFiniteLog) {
  // Light, wide projectile in dense regolith: 2 H Z1 ~ 7e4, Fr_t ~ 10^15000.
  const ScaledDrag d{50.0, 8.7e4, 0.4};
  EXPECT_TRUE(std::isinf(fr_transition(d)));
  EXPECT_GT(log10_fr_transition(d), 1e4);
  EXPECT_TRUE(std::isfinite(depth_scaled(d, 15.0)));
}

TEST(Eq12ClosedForm, MatchesHighPrecisionReferenceAtPaperFit) {
  for (double fr : {0.0, 0.5, 1.0, 1.5, 1.6, 2.0, 3.0, 6.0, 10.0, 15.0}) {
    const double ref = test::reference_depth(kPaperFit, fr);
    EXPECT_NEAR(depth_scaled(kPaperFit, fr) / ref, 1.0, 1e-12) << "Fr " << fr;   // the design target: 1e-12 relative
  }
}

TEST(Eq12ClosedForm, WeakInertialDragWhereTheFormsCancel) {
  // h' down to 1e-8 m: the printed forms lose ~8 digits; the rewritten ones must not.
  for (double H : {1e-8, 1e-6, 1e-4, 1e-2}) {
    const ScaledDrag d{4.07, H, 0.4};
    for (double fr : {0.0, 0.3, 1.0, 3.0, 10.0}) {
      const double ref = test::reference_depth(d, fr);
      EXPECT_NEAR(depth_scaled(d, fr) / ref, 1.0, 1e-12) << "H " << H << " Fr " << fr;
    }
  }
}

TEST(Eq12ClosedForm, PeakDecelerationAtPaperFit) {
  // Regime II: maximum at Z1 where deceleration is F - 1 + H u1 (or at contact if larger).
  const double fr = 3.0;
  const double u1 = speed2_at_z1_scaled(kPaperFit, fr);
  EXPECT_DOUBLE_EQ(peak_deceleration_scaled(kPaperFit, fr),
                   std::max(kPaperFit.H * fr * fr - 1.0, kPaperFit.F - 1.0 + kPaperFit.H * u1));
}

}  // namespace
}  // namespace regolith::model
