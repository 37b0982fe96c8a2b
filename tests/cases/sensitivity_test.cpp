// Sensitivity curves: monotone in angle and density, the reading backwards inverts them, the
// regime labels agree with z_stop <= z_1, and the Fig. 12 bands are ordered.
#include "regolith/cases/sensitivity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "regolith/model/eq12_closed_form.h"

namespace regolith::cases {
namespace {

TEST(Sensitivity, DepthFallsWithAngleAndDensityAndRisesWithFroude) {
  const SensitivitySetup s;
  for (const auto& curve : {depth_vs_friction_angle(s), depth_vs_bulk_density(s)}) {
    ASSERT_EQ(curve.size(), s.froude.size() * s.samples);
    for (std::size_t i = 1; i < curve.size(); ++i)
      if (curve[i].froude == curve[i - 1].froude) {
        EXPECT_LT(curve[i].z_stop_m, curve[i - 1].z_stop_m) << i;
      }
    for (int j = 0; j < s.samples; ++j)   // Fr 0 < 3 < 10 at each abscissa
      EXPECT_LT(curve[j].z_stop_m, curve[s.samples + j].z_stop_m);
  }
}

TEST(Sensitivity, RegimeLabelIsDepthAgainstZ1) {
  const SensitivitySetup s;
  for (const auto& p : depth_vs_friction_angle(s)) {
    const double z_over_d = p.z_stop_m / s.projectile.diameter_m;
    EXPECT_EQ(p.regime, z_over_d <= s.constants.z1_ratio ? "I" : "II") << p.froude << " " << p.x;
  }
}

TEST(Sensitivity, ReadingBackwardsInvertsTheCurves) {
  const SensitivitySetup s;
  for (double fr : s.froude) {
    for (double phi : {15.0, 22.0, 37.5}) {
      const model::Material m{phi * M_PI / 180.0, s.fixed_bulk_density_kgpm3};
      const double z = model::depth_scaled(model::scaled(model::physical_drag(s.projectile, m, 9.81)), fr) *
                       s.projectile.diameter_m;
      const auto back = friction_angle_for_depth(s, fr, z);
      ASSERT_TRUE(back);
      // The root is bracketed to 50 bits; the depth's slope keeps the angle within 1e-9 deg.
      EXPECT_NEAR(*back, phi, 1e-9) << fr;
    }
    for (double rho : {1100.0, 1400.0, 2300.0}) {
      const model::Material m{s.fixed_friction_angle_deg * M_PI / 180.0, rho};
      const double z = model::depth_scaled(model::scaled(model::physical_drag(s.projectile, m, 0.01)), fr) *
                       s.projectile.diameter_m;
      const auto back = bulk_density_for_depth(s, fr, z);
      ASSERT_TRUE(back);
      EXPECT_NEAR(*back, rho, 1e-7) << fr;   // 50 bits of a 1e3 number
    }
  }
  EXPECT_FALSE(friction_angle_for_depth(s, 3.0, 10.0));    // deeper than the 10 deg curve
  EXPECT_FALSE(friction_angle_for_depth(s, 3.0, 1e-4));    // shallower than the 50 deg curve
}

TEST(Sensitivity, FroudeBandsOrderedAndTransitionsOfTheBands) {
  const SensitivitySetup s;
  MaterialCase a;
  a.name = "a";
  a.bulk_density_kgpm3.value = 1850;
  a.friction_angle_deg = {30, 50, "s", false, ""};
  const auto pts = depth_vs_froude(s, {a}, 15.0, 61);
  ASSERT_EQ(pts.size(), 61u);
  for (const auto& p : pts) EXPECT_LE(p.z_over_d_lo, p.z_over_d_hi);
  const auto t = transitions(s, {a});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_LT(t[0].fr_transition_lo, t[0].fr_transition_hi);
  // At Fr_t the depth is z_1 (paper Eq. 9): check at the band's ends.
  const auto d50 = model::scaled(model::physical_drag(s.projectile, {50 * M_PI / 180, 1850}, 1.0));
  const auto d30 = model::scaled(model::physical_drag(s.projectile, {30 * M_PI / 180, 1850}, 1.0));
  const double lo = std::min(model::fr_transition(d50), model::fr_transition(d30));
  EXPECT_EQ(t[0].fr_transition_lo, lo);
  // 1e-9: Fr_t is ill-conditioned (MODEL-NOTES); its depth is z_1 to that order.
  EXPECT_NEAR(model::depth_scaled(lo == model::fr_transition(d50) ? d50 : d30, lo), 0.4, 1e-9);
}

TEST(Sensitivity, AMaterialWithoutArrestHasNoTransitionNotZero) {
  // A fluffy bed (50 kg/m^3) under a 1 kg, 10 cm sphere: f_o < m g at 2 deg, not at 60 deg.
  SensitivitySetup s;
  MaterialCase fluffy;
  fluffy.name = "fluffy";
  fluffy.bulk_density_kgpm3.value = 50.0;
  fluffy.friction_angle_deg.min = 2.0;
  fluffy.friction_angle_deg.max = 60.0;
  const auto t = transitions(s, {fluffy});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(t[0].no_arrest_lo);
  EXPECT_FALSE(t[0].no_arrest_hi);
  EXPECT_EQ(t[0].fr_transition_lo, 0.0);   // the placeholder the flag marks
  fluffy.friction_angle_deg.max = 3.0;
  EXPECT_TRUE(transitions(s, {fluffy})[0].no_arrest_hi);
  const MaterialCase beads{"beads", "", {1400.0, "", false, "", {}, {}, {}}, {22.0, 22.0, "", false, ""}};
  const auto b = transitions(s, {beads});
  EXPECT_FALSE(b[0].no_arrest_lo || b[0].no_arrest_hi);
}

}  // namespace
}  // namespace regolith::cases
