#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "regolith/model/drag_law.h"
#include "regolith/model/prediction.h"

namespace regolith::model {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kOdeTarget = 1e-9;   // the project's ODE target at default tolerances
const Material kGlassBeads{22.0 * kPi / 180.0, 1400.0};   // Sunday et al. 2022 glass beads

using Params = std::map<std::string, double>;

Projectile sphere(double mass_kg, double diameter_m) {
  return {mass_kg, diameter_m, std::nullopt, std::nullopt};
}

LawContext context(const Projectile& p, double g, std::optional<Material> mat = std::nullopt) {
  return {p, mat, g};
}

double froude(double v_mps, const LawContext& ctx) {
  return v_mps / std::sqrt(ctx.gravity_mps2 * ctx.projectile.diameter_m);
}

struct LawRun {
  double closed_m;      // closed_form_depth_m
  Prediction ode;       // predict_law with default PredictOptions
};

LawRun run(const std::string& name, const Params& params, const LawContext& ctx, double v_mps) {
  const auto law = make_law(name, params, ctx);
  const auto closed = law->closed_form_depth_m(v_mps);
  EXPECT_TRUE(closed.has_value()) << name;
  return {closed.value_or(std::nan("")), predict_law(*law, ctx, froude(v_mps, ctx))};
}

// ODE against closed form, and the closed form against DRAG-LAWS.md's printed z_stop (6
// significant digits, so half a unit of the last one).
void expect_depth(const LawRun& r, double printed_m, double half_unit_m) {
  EXPECT_EQ(r.ode.method, "ode");
  EXPECT_NEAR(r.ode.z_stop_m / r.closed_m, 1.0, kOdeTarget);
  EXPECT_NEAR(r.closed_m, printed_m, half_unit_m);   // the table's printed digits
}

std::string message_of(const std::string& name, const Params& params, const LawContext& ctx) {
  try {
    make_law(name, params, ctx);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

// ---------------------------------------------------------------------------------------------
// DRAG-LAWS.md "Numeric checks": parameter sets that give the depths printed there.

TEST(Table1Laws, LohseSetsAAndB) {
  // A: Lohse's 133 g, 4 cm ball released at rest, kappa = 2 m g / z = 11.6 N/m.
  const auto a = context(sphere(0.133, 0.04), 9.81);
  expect_depth(run("lohse2004", {{"kappa", 11.6}}, a, 0.0), 0.224953, 5e-7);
  // B: kappa / m = 500 s^-2, 2 m/s.
  const auto b = context(sphere(0.1, 0.04), 9.81);
  expect_depth(run("lohse2004", {{"kappa", 50.0}}, b, 2.0), 0.111189, 5e-7);
  // From rest the printed 2 m g / kappa, exactly.
  const auto law = make_law("lohse2004", {{"kappa", 11.6}}, a);
  EXPECT_NEAR(*law->closed_form_depth_m(0.0), 2.0 * 0.133 * 9.81 / 11.6, 1e-16);   // rounding
}

TEST(Table1Laws, KangSetsAAndB) {
  const auto ctx = context(sphere(1.0, 0.1), 9.81, kGlassBeads);
  // A: f0 < m g.
  expect_depth(run("kang2018", {{"kappa", 10.0}, {"f0", 5.0}}, ctx, 1.0), 0.0352319, 5e-8);
  // B: f0 > m g, the conjugate root form.
  expect_depth(run("kang2018", {{"kappa", 5.0}, {"f0", 20.0}}, ctx, 3.0), 0.111660, 5e-7);
}

TEST(Table1Laws, KangFromRestWithFrictionAboveWeightDoesNotMove) {
  const auto ctx = context(sphere(1.0, 0.1), 9.81, kGlassBeads);
  const auto law = make_law("kang2018", {{"kappa", 5.0}, {"f0", 20.0}}, ctx);
  EXPECT_EQ(*law->closed_form_depth_m(0.0), 0.0);
  EXPECT_EQ(predict_law(*law, ctx, 0.0).z_stop_m, 0.0);
}

TEST(Table1Laws, DeBruynWalshSetsAAndBWithDuration) {
  // A: m 1 kg, f0 20 N, b 5 kg/s, 2 m/s. B (g = 0.1): s = b v / (f0 - m g) = 1, m a / b^2 = 0.1 m.
  struct Set {
    double g, f0, b, v, printed, half_unit;
  };
  for (const Set s : {Set{9.81, 20.0, 5.0, 2.0, 0.121291, 5e-7},
                      Set{0.1, 0.2, 1.0, 0.1, 0.0306853, 5e-8}}) {
    const auto ctx = context(sphere(1.0, 0.1), s.g);
    const LawRun r = run("de_bruyn_walsh2004", {{"f0", s.f0}, {"b", s.b}}, ctx, s.v);
    expect_depth(r, s.printed, s.half_unit);
    const double a = s.f0 - 1.0 * s.g;
    const double t = (1.0 / s.b) * std::log1p(s.b * s.v / a);   // t = (m/b) ln(1 + s)
    EXPECT_NEAR(r.ode.t_stop_s / t, 1.0, kOdeTarget);
  }
  // Set B is s = 1: z = (m a / b^2)(1 - ln 2).
  const auto b = make_law("de_bruyn_walsh2004", {{"f0", 0.2}, {"b", 1.0}},
                          context(sphere(1.0, 0.1), 0.1));
  EXPECT_NEAR(*b->closed_form_depth_m(0.1) / (0.1 * (1.0 - std::log(2.0))), 1.0,
              1e-14);   // rounding
}

TEST(Table1Laws, ClarkBehringerFroudeScaling) {
  // Sunday's glass-bead fit (defaults f0_prime 4.07 kg, h 16.6 kg/m), 1 kg, 10 cm, Fr = 3.
  const double fr = 3.0;
  double z_over_d[2];
  int i = 0;
  for (double g : {9.81, 0.001}) {
    const auto ctx = context(sphere(1.0, 0.1), g);
    const double v = fr * std::sqrt(g * 0.1);
    const LawRun r = run("clark_behringer2013", {}, ctx, v);
    expect_depth(r, 0.0532907, 5e-8);
    EXPECT_NEAR(r.ode.froude, fr, 1e-15);
    z_over_d[i++] = r.ode.z_stop_over_d;
  }
  EXPECT_NEAR(z_over_d[0] / z_over_d[1], 1.0, 2.0 * kOdeTarget);   // two ODE runs, each 1e-9
}

TEST(Table1Laws, KatsuragiDurianSteelSphereAndSundaySphere) {
  // 1" steel (7800 kg/m^3) into a bed of 1500 kg/m^3, mu 0.45, at 2 m/s; defaults 8.0 / 2.7.
  const double d = 0.0254, rho_p = 7800.0;
  Projectile steel{rho_p * kPi / 6.0 * d * d * d, d, std::nullopt, rho_p};
  const auto a = context(steel, 9.81, Material{std::atan(0.45), 1500.0});
  expect_depth(run("katsuragi_durian2013", {}, a, 2.0), 0.0503022, 5e-8);
  // Sunday's 1 kg, 10 cm sphere on glass beads at g = 0.1, 0.5 m/s (Fr = 5).
  const auto b = context(sphere(1.0, 0.1), 0.1, kGlassBeads);
  expect_depth(run("katsuragi_durian2013", {}, b, 0.5), 0.111274, 5e-7);
}

TEST(Table1Laws, KatsuragiDurianInertialDragCarriesMu) {
  // DRAG-LAWS.md: with Sunday's eta = 3.7, h = 3.7 * 0.404 * 1400 * A = 16.4 kg/m, the fit's
  // 16.6 only because mu multiplies eta.
  const auto ctx = context(sphere(1.0, 0.1), 9.81, kGlassBeads);
  const auto law = make_law("katsuragi_durian2013", {{"alpha", 19.6}, {"eta", 3.7}}, ctx);
  EXPECT_NEAR(law->inertial_kgpm(0.0), 16.4, 0.05);   // 3 digits of DRAG-LAWS.md
  const double area = kPi * 0.01 / 4.0, mu = std::tan(kGlassBeads.friction_angle_rad);
  EXPECT_NEAR(law->inertial_kgpm(0.0), 3.7 * mu * 1400.0 * area, 1e-13);   // rounding
}

TEST(Table1Laws, AmbrosoSetsIndependentOfInertialDrag) {
  const auto ctx = context(sphere(1.0, 0.1), 9.81);
  // A: z0 2 cm, 5 cm/s (trigonometric branch).
  expect_depth(run("ambroso2005", {{"z0", 0.02}, {"h", 1.0}}, ctx, 0.05), 0.0200634, 5e-8);
  // B and B' (h x 10): z0 1 cm, 2 m/s (hyperbolic branch), the same depth.
  expect_depth(run("ambroso2005", {{"z0", 0.01}, {"h", 1.0}}, ctx, 2.0), 0.0285377, 5e-8);
  expect_depth(run("ambroso2005", {{"z0", 0.01}, {"h", 10.0}}, ctx, 2.0), 0.0285377, 5e-8);
  // From rest the sinkage is z0; the cubic z^3 = z0^2 (z + v^2 / 2g) holds on both branches.
  const auto law = make_law("ambroso2005", {{"z0", 0.01}, {"h", 1.0}}, ctx);
  EXPECT_NEAR(*law->closed_form_depth_m(0.0), 0.01, 1e-17);   // rounding
  for (double v : {0.01, 0.2, 2.0, 20.0}) {
    const double z = *law->closed_form_depth_m(v);
    EXPECT_NEAR(z * z * z / (1e-4 * (z + v * v / (2.0 * 9.81))), 1.0, 1e-14) << v;   // rounding
  }
  EXPECT_EQ(law->friction_N(0.0), 0.0);
  EXPECT_NEAR(law->friction_N(100.0) / 9.81, 1.0, 1e-12);   // f -> m g at depth
}

// ---------------------------------------------------------------------------------------------
// Laws for which DRAG-LAWS.md prints depths without their parameters: sets of their own, with
// references from the energy equation integrated by 40-digit quadrature (mpmath) and bisected,
// independent of the forms used in the code.

constexpr double kReferenceTol = 1e-12;   // the closed forms are exact up to rounding

TEST(Table1Laws, BrzinskiBothRegimes) {
  // 100 g, 10 cm sphere on glass beads, alpha = 20 (">1"); regime I from rest and at 1 m/s,
  // regime II at 5 m/s.
  const auto ctx = context(sphere(0.1, 0.1), 9.81, kGlassBeads);
  struct Set {
    double v, reference;
    const char* regime;
  };
  for (const Set s : {Set{0.0, 0.013453598243314560832, "I"},
                      Set{1.0, 0.024376963777972517348, "I"},
                      Set{5.0, 0.070405097831013991168, "II"}}) {
    const LawRun r = run("brzinski2013", {{"alpha", 20.0}}, ctx, s.v);
    EXPECT_NEAR(r.closed_m / s.reference, 1.0, kReferenceTol) << s.v;
    EXPECT_NEAR(r.ode.z_stop_m / r.closed_m, 1.0, kOdeTarget) << s.v;
    EXPECT_STREQ(regime_name(r.ode.regime), s.regime) << s.v;
  }
  // f is C^1 where the sphere is half immersed: both branches give c D^3 / 12 there, and the
  // one-sided slopes (c D^2 / 4 on both sides, f'' = 0 on both) agree to O(step^2).
  const auto law = make_law("brzinski2013", {{"alpha", 20.0}}, ctx);
  const double f_half = law->friction_N(0.05), step = 1e-5;
  const double c = 20.0 * std::tan(kGlassBeads.friction_angle_rad) * 1400.0 * 9.81 * kPi;
  EXPECT_NEAR(f_half / (c * 1e-3 / 12.0), 1.0, 1e-15);   // rounding
  const double left = (f_half - law->friction_N(0.05 - step)) / step;
  const double right = (law->friction_N(0.05 + step) - f_half) / step;
  EXPECT_NEAR(left / right, 1.0, 1e-7);   // O(step^2 / D^2) plus rounding / step
  EXPECT_EQ(law->kinks_m(), std::vector<double>{0.05});
}

TEST(Table1Laws, TsimringVolfsonBothRegimes) {
  // 1 kg, 10 cm sphere on glass beads, alpha = 50, z1 = 5 cm, h = 2 kg/m.
  const auto ctx = context(sphere(1.0, 0.1), 9.81, kGlassBeads);
  const Params p{{"alpha", 50.0}, {"z1", 0.05}, {"h", 2.0}};
  struct Set {
    double v, reference;
    const char* regime;
  };
  for (const Set s : {Set{0.0, 0.032057373644589592544, "I"},
                      Set{0.5, 0.036769959272033345536, "I"},
                      Set{1.0, 0.045330947121190260293, "I"},
                      Set{3.0, 0.096290740891034909105, "II"}}) {
    const LawRun r = run("tsimring_volfson2005", p, ctx, s.v);
    EXPECT_NEAR(r.closed_m / s.reference, 1.0, kReferenceTol) << s.v;
    EXPECT_NEAR(r.ode.z_stop_m / r.closed_m, 1.0, kOdeTarget) << s.v;
    EXPECT_STREQ(regime_name(r.ode.regime), s.regime) << s.v;
  }
}

TEST(Table1Laws, PachecoVazquezWithAndWithoutInertialDrag) {
  // 100 g, 10 cm sphere, kappa = 50 N/m, lambda = 5 cm (kappa lambda = 2.5 N > m g).
  const auto ctx = context(sphere(0.1, 0.1), 9.81);
  struct Set {
    double h, v, reference;
  };
  for (const Set s : {Set{0.0, 0.0, 0.054775333245400117899},
                      Set{0.0, 1.0, 0.10516313940090107589},
                      Set{0.5, 0.0, 0.04982385082605192611},
                      Set{0.5, 1.0, 0.080663703559432715149}}) {
    const LawRun r =
        run("pacheco_vazquez2011", {{"kappa", 50.0}, {"lambda", 0.05}, {"h", s.h}}, ctx, s.v);
    EXPECT_NEAR(r.closed_m / s.reference, 1.0, kReferenceTol) << s.h << " " << s.v;
    EXPECT_NEAR(r.ode.z_stop_m / r.closed_m, 1.0, kOdeTarget) << s.h << " " << s.v;
  }
}

// ---------------------------------------------------------------------------------------------
// Weak drag: the forms are written so that a vanishing coefficient leaves no 1/h or 1/b terms to
// cancel; each tends to its drag-free limit with a first-order correction of the coefficient's
// relative size (~1e-12 here), so agreement to 1e-10 shows that no digits were lost.

TEST(Table1Laws, WeakDragTendsToDragFreeDepth) {
  const auto ctx = context(sphere(1.0, 0.1), 9.81, kGlassBeads);
  const double mg = 9.81, v = 2.0;
  {  // de Bruyn & Walsh, b -> 0: constant friction, m v^2 / 2a.
    const auto law = make_law("de_bruyn_walsh2004", {{"f0", 20.0}, {"b", 1e-12}}, ctx);
    EXPECT_NEAR(*law->closed_form_depth_m(v) / (v * v / (2.0 * (20.0 - mg))), 1.0, 1e-10);
  }
  {  // Clark & Behringer, h -> 0.
    const auto law = make_law("clark_behringer2013", {{"h", 1e-12}}, ctx);
    EXPECT_NEAR(*law->closed_form_depth_m(v) / (v * v / (2.0 * (4.07 - 1.0) * mg)), 1.0, 1e-10);
  }
  {  // Katsuragi & Durian, eta -> 0: Lohse's depth with the same k.
    const auto law = make_law("katsuragi_durian2013", {{"eta", 1e-12}}, ctx);
    const double k = law->friction_N(1.0);
    EXPECT_NEAR(*law->closed_form_depth_m(v) / ((mg + std::sqrt(mg * mg + k * v * v)) / k), 1.0,
                1e-10);
  }
  {  // Tsimring & Volfson, h -> 0, in both regimes.
    const Params p{{"alpha", 50.0}, {"z1", 0.05}};
    auto with_h = [&](double h) {
      Params q = p;
      q["h"] = h;
      return make_law("tsimring_volfson2005", q, ctx);
    };
    for (double vv : {0.5, 3.0})
      EXPECT_NEAR(*with_h(1e-12)->closed_form_depth_m(vv) / *with_h(0.0)->closed_form_depth_m(vv),
                  1.0, 1e-10)
          << vv;
  }
  {  // Pacheco-Vazquez, h -> 0: the h > 0 form against the h = 0 one.
    auto with_h = [&](double h) {
      return make_law("pacheco_vazquez2011", {{"kappa", 200.0}, {"lambda", 0.1}, {"h", h}}, ctx);
    };
    EXPECT_NEAR(*with_h(1e-12)->closed_form_depth_m(v) / *with_h(0.0)->closed_form_depth_m(v), 1.0,
                1e-10);
  }
}

// ---------------------------------------------------------------------------------------------
// No arrest.

TEST(Table1Laws, NoArrestCasesRunToTheDepthLimit) {
  const auto ctx = context(sphere(1.0, 0.1), 9.81, kGlassBeads);
  struct Case {
    const char* law;
    Params params;
  };
  for (const Case& c : {Case{"de_bruyn_walsh2004", {{"f0", 5.0}, {"b", 5.0}}},
                        Case{"clark_behringer2013", {{"f0_prime", 0.9}}},
                        Case{"tsimring_volfson2005", {{"alpha", 1.0}, {"z1", 0.05}, {"h", 2.0}}},
                        Case{"pacheco_vazquez2011", {{"kappa", 50.0}, {"lambda", 0.1}}}}) {
    const auto law = make_law(c.law, c.params, ctx);
    EXPECT_TRUE(law->never_arrests()) << c.law;
    EXPECT_TRUE(std::isinf(*law->closed_form_depth_m(1.0))) << c.law;
    const Prediction p = predict_law(*law, ctx, froude(1.0, ctx));
    EXPECT_EQ(p.regime, PredictedRegime::no_arrest) << c.law;
    EXPECT_TRUE(std::isinf(p.z_stop_m)) << c.law;
    EXPECT_TRUE(std::isinf(p.t_stop_s)) << c.law;
  }
}

TEST(Table1Laws, LawsThatAlwaysStopSayTheyDo) {
  const auto ctx = context(sphere(1.0, 0.1), 9.81, kGlassBeads);
  EXPECT_FALSE(make_law("lohse2004", {{"kappa", 1e-3}}, ctx)->never_arrests());
  EXPECT_FALSE(make_law("kang2018", {{"kappa", 1e-3}}, ctx)->never_arrests());
  EXPECT_FALSE(make_law("brzinski2013", {{"alpha", 1e-3}}, ctx)->never_arrests());
  EXPECT_FALSE(make_law("katsuragi_durian2013", {}, ctx)->never_arrests());
  EXPECT_FALSE(make_law("ambroso2005", {{"z0", 1.0}, {"h", 0.0}}, ctx)->never_arrests());
  // Boundary cases: friction equal to the weight never brings the projectile to rest.
  EXPECT_TRUE(make_law("clark_behringer2013", {{"f0_prime", 1.0}}, ctx)->never_arrests());
  EXPECT_TRUE(make_law("de_bruyn_walsh2004", {{"f0", 9.81}, {"b", 1.0}}, ctx)->never_arrests());
}

// ---------------------------------------------------------------------------------------------
// Catalogue and errors.

TEST(Table1LawsCatalogue, NamesOrderAndMaterialNeeds) {
  const std::vector<std::string> expected = {
      "lohse2004",           "kang2018",           "brzinski2013",
      "de_bruyn_walsh2004",  "clark_behringer2013", "katsuragi_durian2013",
      "tsimring_volfson2005", "ambroso2005",        "pacheco_vazquez2011",
      "sunday2022"};
  const auto& cat = law_catalogue();
  ASSERT_EQ(cat.size(), expected.size());
  for (std::size_t i = 0; i < cat.size(); ++i) EXPECT_EQ(cat[i].name, expected[i]);
  for (const char* n : {"kang2018", "brzinski2013", "katsuragi_durian2013", "tsimring_volfson2005"})
    EXPECT_TRUE(find_law(n)->needs_material) << n;
  for (const char* n : {"lohse2004", "de_bruyn_walsh2004", "clark_behringer2013", "ambroso2005",
                        "pacheco_vazquez2011", "sunday2022"})
    EXPECT_FALSE(find_law(n)->needs_material) << n;
  const LawInfo* eq12 = find_law("sunday2022");
  EXPECT_EQ(eq12->reference, "Sunday et al. 2022 Eq. 12");
  EXPECT_TRUE(eq12->parameters.empty());
  EXPECT_EQ(find_law("foo"), nullptr);
}

TEST(Table1LawsCatalogue, PublishedDefaults) {
  auto default_of = [](const char* law, const char* key) {
    for (const auto& p : find_law(law)->parameters)
      if (p.key == key) return p.default_value;
    return std::optional<double>(-1.0);
  };
  EXPECT_EQ(default_of("katsuragi_durian2013", "alpha"), 8.0);
  EXPECT_EQ(default_of("katsuragi_durian2013", "eta"), 2.7);
  EXPECT_EQ(default_of("clark_behringer2013", "f0_prime"), 4.07);
  EXPECT_EQ(default_of("clark_behringer2013", "h"), 16.6);
  EXPECT_EQ(default_of("brzinski2013", "alpha"), std::nullopt);      // no published value
  EXPECT_EQ(default_of("tsimring_volfson2005", "z1"), std::nullopt);  // no published value
  EXPECT_EQ(default_of("lohse2004", "kappa"), std::nullopt);
}

TEST(Table1LawsErrors, OutOfRangeParameterNamesKeyValueAndRange) {
  const auto ctx = context(sphere(1.0, 0.1), 9.81, kGlassBeads);
  EXPECT_EQ(message_of("lohse2004", {{"kappa", -3.0}}, ctx),
            "law-param kappa = -3 is out of range: must lie in [1e-12, 1e12] N/m");
  EXPECT_EQ(message_of("clark_behringer2013", {{"h", -1.0}}, ctx),
            "law-param h = -1 is out of range: must lie in [0, 1e12] kg/m");
  EXPECT_EQ(message_of("katsuragi_durian2013", {{"eta", 0.0}}, ctx),
            "law-param eta = 0 is out of range: must lie in [1e-12, 1e12]");
  EXPECT_EQ(message_of("pacheco_vazquez2011",
                       {{"kappa", 1.0}, {"lambda", std::numeric_limits<double>::infinity()}}, ctx),
            "law-param lambda = inf is out of range: must lie in [1e-12, 1e12] m");
  EXPECT_EQ(message_of("de_bruyn_walsh2004", {{"f0", std::nan("")}, {"b", 1.0}}, ctx),
            "law-param f0 = nan is out of range: must lie in [1e-12, 1e12] N");
  // The edges: the bound itself is accepted, the next double outside is not.
  EXPECT_EQ(message_of("lohse2004", {{"kappa", 1e12}}, ctx), "(no exception)");
  EXPECT_EQ(message_of("lohse2004", {{"kappa", std::nextafter(1e12, 2e12)}}, ctx),
            "law-param kappa = 1.0000000000000001e12 is out of range: must lie in [1e-12, 1e12] N/m");
}

TEST(Table1LawsErrors, MissingRequiredParameter) {
  const auto ctx = context(sphere(1.0, 0.1), 9.81, kGlassBeads);
  EXPECT_EQ(message_of("lohse2004", {}, ctx),
            "law-param kappa is required for lohse2004: must lie in [1e-12, 1e12] N/m");
  EXPECT_EQ(message_of("tsimring_volfson2005", {{"alpha", 1.0}, {"h", 1.0}}, ctx),
            "law-param z1 is required for tsimring_volfson2005: must lie in [1e-12, 1e12] m");
}

TEST(Table1LawsErrors, UnknownLawAndUnknownKey) {
  const auto ctx = context(sphere(1.0, 0.1), 9.81, kGlassBeads);
  EXPECT_EQ(message_of("foo", {}, ctx),
            "law = foo is unknown; known laws: lohse2004, kang2018, brzinski2013, "
            "de_bruyn_walsh2004, clark_behringer2013, katsuragi_durian2013, "
            "tsimring_volfson2005, ambroso2005, pacheco_vazquez2011, sunday2022");
  EXPECT_EQ(message_of("lohse2004", {{"kappa", 1.0}, {"zeta", 2.0}}, ctx),
            "law-param zeta is not a parameter of lohse2004; its parameters: kappa");
  EXPECT_EQ(message_of("pacheco_vazquez2011", {{"mu", 2.0}}, ctx),
            "law-param mu is not a parameter of pacheco_vazquez2011; its parameters: kappa, "
            "lambda, h");
}

TEST(Table1LawsErrors, DefaultLawIsNotBuiltHere) {
  const auto ctx = context(sphere(1.0, 0.1), 9.81, kGlassBeads);
  EXPECT_EQ(message_of("sunday2022", {}, ctx),
            "law = sunday2022 is the default Eq. 12 law and takes no --law-param; it is "
            "predicted by its closed forms");
}

TEST(Table1LawsErrors, MaterialRequiredWhereTheLawUsesIt) {
  const auto bare = context(sphere(1.0, 0.1), 9.81);
  EXPECT_EQ(message_of("katsuragi_durian2013", {}, bare),
            "law = katsuragi_durian2013 needs the regolith material: give its friction angle and "
            "bulk density");
  EXPECT_EQ(message_of("kang2018", {{"kappa", 1.0}}, bare),
            "law = kang2018 needs the regolith material: give its friction angle and bulk density");
  EXPECT_EQ(message_of("brzinski2013", {{"alpha", 1.0}}, bare),
            "law = brzinski2013 needs the regolith material: give its friction angle and bulk "
            "density");
  EXPECT_EQ(message_of("tsimring_volfson2005", {{"alpha", 1.0}, {"z1", 0.1}, {"h", 1.0}}, bare),
            "law = tsimring_volfson2005 needs the regolith material: give its friction angle and "
            "bulk density");
  // Laws without mu or rho_g build without it.
  EXPECT_NO_THROW(make_law("lohse2004", {{"kappa", 1.0}}, bare));
  EXPECT_NO_THROW(make_law("clark_behringer2013", {}, bare));
}

TEST(Table1LawsErrors, BadContextIsRejected) {
  EXPECT_EQ(message_of("lohse2004", {{"kappa", 1.0}}, context(sphere(1.0, 0.1), 0.0)),
            "gravity = 0 is out of range: must be a finite number > 0 (m/s^2)");
  EXPECT_EQ(message_of("lohse2004", {{"kappa", 1.0}}, context(sphere(-1.0, 0.1), 9.81)),
            "mass = -1 is out of range: must be a finite number > 0 (kg)");
  EXPECT_EQ(message_of("katsuragi_durian2013", {},
                       context(sphere(1.0, 0.1), 9.81, Material{kPi / 2.0, 1400.0})),
            "friction-angle = 90 is out of range: must lie in (0, 90) degrees");
}

}  // namespace
}  // namespace regolith::model
