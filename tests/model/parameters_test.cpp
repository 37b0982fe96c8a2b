#include "regolith/model/parameters.h"

#include <gtest/gtest.h>

#include <cmath>

#include "regolith/model/eq12_closed_form.h"

namespace regolith::model {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Projectile kPaperSphere{1.0, 0.1, std::nullopt, std::nullopt};
const Material kGlassBeads{22.0 * kPi / 180.0, 1400.0};

TEST(Parameters, SphereDensityAndArea) {
  EXPECT_NEAR(kPaperSphere.density(), 1.0 / (kPi * 1e-3 / 6.0), 1e-9);   // rounding only
  EXPECT_NEAR(kPaperSphere.area(), kPi * 0.01 / 4.0, 1e-15);
}

TEST(Parameters, AlphaEtaRecomputedFromPaperFit) {
  // Paper Sect. 4.1: the fit (4.07 kg, 1.66 kg, 0.4) on glass beads gives alpha 19.6, eta 3.74.
  const Eq12Drag d = fit_drag(kPaperSphere, 9.81);
  const AlphaEta ae = alpha_eta_from_drag(d, kPaperSphere, kGlassBeads);
  EXPECT_NEAR(ae.alpha, 19.61, 0.005);   // the paper's rounding
  EXPECT_NEAR(ae.eta, 3.737, 0.0005);    // MODEL-NOTES value, 4 digits
}

TEST(Parameters, PhysicalPathReproducesPaperFitWithinRoundingOfConstants) {
  // 19.6 / 3.7 are the fit's 19.61 / 3.737 rounded: f_o and h within 0.1 % and 1 %.
  const Eq12Drag phys = physical_drag(kPaperSphere, kGlassBeads, 9.81);
  const Eq12Drag fit = fit_drag(kPaperSphere, 9.81);
  EXPECT_NEAR(phys.f_o_N / fit.f_o_N, 1.0, 1e-3);
  EXPECT_NEAR(phys.h_kgpm / fit.h_kgpm, 1.0, 1e-2);
  EXPECT_DOUBLE_EQ(phys.z_1_m, 0.04);
}

TEST(Parameters, ScaledFormIsGravityFree) {
  const ScaledDrag a = scaled(physical_drag(kPaperSphere, kGlassBeads, 9.81));
  const ScaledDrag b = scaled(physical_drag(kPaperSphere, kGlassBeads, 1e-3));
  EXPECT_NEAR(a.F, b.F, 1e-14 * a.F);   // g cancels up to one rounding
  EXPECT_EQ(a.H, b.H);
  EXPECT_EQ(a.Z1, b.Z1);
}

TEST(Parameters, TableTwoFroudeNumbers) {
  // Paper Table 2: v_c, g, D' -> Fr about 18, 24, 10, 0.1, 35.
  EXPECT_NEAR(froude_number(0.12, 1.4e-4, 0.32), 18.0, 0.5);
  EXPECT_NEAR(froude_number(0.1, 6.0e-5, 0.30), 24.0, 0.5);
  EXPECT_NEAR(froude_number(0.5, 6.0e-3, 0.44), 10.0, 0.5);
  EXPECT_NEAR(froude_number(0.001, 6.0e-3, 0.02), 0.1, 0.05);
  EXPECT_NEAR(froude_number(0.1, 5.0e-5, 0.16), 35.0, 0.5);
}

TEST(Parameters, ChecksNameFieldValueAndRange) {
  EXPECT_FALSE(check_positive_finite("mass", 1.0, "kg"));
  EXPECT_EQ(*check_positive_finite("mass", -1.0, "kg"),
            "mass = -1 is out of range: must be a finite number > 0 (kg)");
  EXPECT_TRUE(check_positive_finite("mass", std::nan(""), "kg"));
  EXPECT_TRUE(check_positive_finite("gravity", INFINITY, "m/s^2"));
  EXPECT_EQ(*check_friction_angle_deg("friction-angle", 90.0),
            "friction-angle = 90 is out of range: must lie in (0, 90) degrees");
  EXPECT_TRUE(check_friction_angle_deg("friction-angle", 0.0));
  EXPECT_FALSE(check_friction_angle_deg("friction-angle", 45.0));
}

}  // namespace
}  // namespace regolith::model
