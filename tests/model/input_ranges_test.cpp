// The accepted input ranges: each bound accepted, the next double outside it rejected with the
// field, value and range named, and every corner of the accepted box giving a finite result (or
// no_arrest) with no NaN and no exception, by the closed forms on both paths.
#include "regolith/model/input_ranges.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "regolith/model/prediction.h"

namespace regolith::model {
namespace {

constexpr double kPi = 3.14159265358979323846;

double lo(const char* name) { return input_range(name).lo; }
double hi(const char* name) { return input_range(name).hi; }

TEST(InputRanges, EveryRangeIsFiniteOrderedAndExplained) {
  ASSERT_GE(input_ranges().size(), 15u);
  for (const auto& r : input_ranges()) {
    EXPECT_TRUE(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo >= 0.0 && r.lo < r.hi) << r.name;
    EXPECT_GT(std::string(r.why).size(), 20u) << r.name;
  }
  EXPECT_THROW(input_range("no-such-input"), std::logic_error);
}

TEST(InputRanges, BoundsAreAcceptedAndTheNextDoubleOutsideIsNot) {
  for (const auto& r : input_ranges()) {
    EXPECT_FALSE(range_problem(r.name, r.lo)) << r.name;
    EXPECT_FALSE(range_problem(r.name, r.hi)) << r.name;
    EXPECT_TRUE(range_problem(r.name, std::nextafter(r.lo, -1.0))) << r.name;
    EXPECT_TRUE(range_problem(r.name, std::nextafter(r.hi, 2.0 * r.hi))) << r.name;
    EXPECT_TRUE(range_problem(r.name, std::numeric_limits<double>::quiet_NaN())) << r.name;
    EXPECT_TRUE(range_problem(r.name, std::numeric_limits<double>::infinity())) << r.name;
  }
}

TEST(InputRanges, MessageNamesFieldValueAndRange) {
  EXPECT_EQ(*range_problem("mass", 1e308, "--mass"),
            "--mass = 1e308 is out of range: must lie in [1e-9, 1e12] kg");
  EXPECT_EQ(*range_problem("mass", 1e-320), "mass = 1e-320 is out of range: must lie in [1e-9, 1e12] kg");
  // Just outside a bound prints every digit, never the bound itself.
  EXPECT_EQ(*range_problem("friction-angle", std::nextafter(89.0, 90.0), "phi"),
            "phi = 89.00000000000001 is out of range: must lie in [1, 89] deg");
  EXPECT_EQ(*range_problem("z1-ratio", 0.0), "z1-ratio = 0 is out of range: must lie in [1e-3, 100]");
  EXPECT_EQ(*range_problem("law-param", -1.0, "law-param h", "kg/m"),
            "law-param h = -1 is out of range: must lie in [1e-12, 1e12] kg/m");
  try {
    check_range("gravity", 1e-320, "gravity_mps2");
    FAIL() << "no exception";
  } catch (const InputRangeError& e) {
    EXPECT_EQ(std::string(e.what()),
              "gravity_mps2 = 1e-320 is out of range: must lie in [1e-9, 1e4] m/s^2");
  }
}

void expect_whole(const Prediction& p, const std::string& where) {
  for (double v : {p.froude, p.z_stop_m, p.t_stop_s, p.t_stop_vstar_s, p.z_stop_over_d,
                   p.t_stop_scaled, p.a_peak_mps2, p.z_h_m, *p.f_o_N, *p.h_kgpm, *p.z_1_m})
    ASSERT_FALSE(std::isnan(v)) << where;
  if (p.fr_transition) {
    ASSERT_FALSE(std::isnan(*p.fr_transition)) << where;
  }
  if (p.regime == PredictedRegime::no_arrest) {
    EXPECT_TRUE(std::isinf(p.z_stop_m) && std::isinf(p.t_stop_s)) << where;
    EXPECT_FALSE(p.fr_transition) << where;   // no arrest at any Fr: no transition
  } else {
    EXPECT_TRUE(std::isfinite(p.z_stop_m) && p.z_stop_m > 0.0) << where;
    EXPECT_TRUE(std::isfinite(p.t_stop_s) && p.t_stop_s > 0.0) << where;
    EXPECT_TRUE(std::isfinite(p.a_peak_mps2) && p.a_peak_mps2 >= 0.0) << where;
  }
}

std::string at(std::initializer_list<double> v) {
  std::string s;
  for (double x : v) s += message_number(x) + " ";
  return s;
}

TEST(InputRanges, EveryCornerOfThePhysicalPathIsFinite) {
  int cases = 0;
  for (double m : {lo("mass"), hi("mass")})
    for (double D : {lo("diameter"), hi("diameter")})
      for (double g : {lo("gravity"), hi("gravity")})
        for (double v : {0.0, 1.0, hi("velocity")})
          for (double phi : {lo("friction-angle"), hi("friction-angle")})
            for (double rho : {lo("bulk-density"), hi("bulk-density")})
              for (int shape = 0; shape < 5; ++shape) {
                Projectile p{m, D, std::nullopt, std::nullopt};
                if (shape == 1) p.area_m2 = lo("area");
                if (shape == 2) p.area_m2 = hi("area");
                if (shape == 3) p.density_kgpm3 = lo("projectile-density");
                if (shape == 4) p.density_kgpm3 = hi("projectile-density");
                for (const ScalingConstants& k :
                     {ScalingConstants{}, ScalingConstants{lo("alpha"), hi("eta"), lo("z1-ratio")},
                      ScalingConstants{hi("alpha"), lo("eta"), hi("z1-ratio")}}) {
                  const Eq12Drag d = physical_drag(p, Material{phi * kPi / 180.0, rho}, g, k);
                  const double fr = froude_number(v, g, D);
                  ASSERT_LE(fr, hi("froude"));
                  expect_whole(predict_eq12(d, fr),
                               at({m, D, g, v, phi, rho, double(shape), k.alpha, k.eta, k.z1_ratio}));
                  ++cases;
                }
              }
  EXPECT_EQ(cases, 2 * 2 * 2 * 3 * 2 * 2 * 5 * 3);
}

TEST(InputRanges, EveryCornerOfTheFitPathIsFinite) {
  for (double m : {lo("mass"), hi("mass")})
    for (double D : {lo("diameter"), hi("diameter")})
      for (double g : {lo("gravity"), hi("gravity")})
        for (double fr : {0.0, 1.0, hi("froude")})
          for (double f0 : {lo("f0-prime"), hi("f0-prime")})
            for (double h : {lo("h-prime"), hi("h-prime")})
              for (double z1 : {lo("z1-ratio"), hi("z1-ratio")}) {
                const Eq12Drag d = fit_drag(Projectile{m, D, std::nullopt, std::nullopt}, g,
                                            FitConstants{f0, h, z1});
                expect_whole(predict_eq12(d, fr), at({m, D, g, fr, f0, h, z1}));
              }
}

}  // namespace
}  // namespace regolith::model
