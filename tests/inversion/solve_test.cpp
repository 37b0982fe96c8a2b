// The front door: each method reached through solve() gives what the method itself gives, in
// the common summary, with the flags every method shares.
#include "regolith/inversion/solve.h"

#include <gtest/gtest.h>

#include "inversion/methods_fixtures.h"

namespace regolith::inversion {
namespace {

TEST(Solve, MethodNamesReadBack) {
  for (Method m : {Method::grid, Method::mcmc, Method::lsq})
    EXPECT_EQ(method_named(method_name(m)), m) << method_name(m);
  EXPECT_FALSE(method_named("Grid").has_value());
  EXPECT_FALSE(method_named("").has_value());
}

// One impact with independent errors goes to the single-impact grid, to the last bit.
TEST(Solve, TheGridOnOneImpactIsTheSingleImpactGrid) {
  const SiteProblem site = test::phobos_site(32.0, 0.0, 0.05, 0.03);
  ASSERT_TRUE(is_single_impact_problem(site));
  SolveOptions opt;
  opt.grid.grid.curve_points = 0;
  const SitePosterior s = solve(site, opt);
  const Posterior g = grid_posterior(single_impact_problem(site), opt.grid.grid);
  ASSERT_EQ(s.parameters.size(), 1u);
  EXPECT_EQ(s.method, "grid");
  EXPECT_EQ(s.parameters[0].median, g.median);
  EXPECT_EQ(s.parameters[0].ci95_lo, g.ci95_lo);
  EXPECT_EQ(s.parameters[0].ci95_hi, g.ci95_hi);
  EXPECT_EQ(s.caveats.flag_names(), g.caveats.flag_names());
  EXPECT_TRUE(s.curve.empty());   // none asked for
}

// site_of is the converse of single_impact_problem: a Problem through both comes back the same
// (its Froude numbers through the speed to rounding), and solves to the same interval.
TEST(Solve, AProblemAsASiteComesBackTheSame) {
  const Problem p = single_impact_problem(test::phobos_site(32.0, 0.0, 0.05, 0.03));
  const SiteProblem site = site_of(p);
  ASSERT_TRUE(is_single_impact_problem(site));
  const Problem q = single_impact_problem(site);
  EXPECT_EQ(q.target, p.target);
  EXPECT_EQ(q.known.projectile.mass_kg, p.known.projectile.mass_kg);
  EXPECT_EQ(q.known.gravity_mps2, p.known.gravity_mps2);
  EXPECT_EQ(q.known.property, p.known.property);
  EXPECT_NEAR(q.known.froude, p.known.froude, 4e-16 * p.known.froude);   // x s / s: two roundings
  EXPECT_NEAR(q.known.froude_sigma, p.known.froude_sigma, 4e-16 * p.known.froude_sigma);
  EXPECT_EQ(q.obs.depth_m, p.obs.depth_m);
  EXPECT_EQ(q.prior.lo, p.prior.lo);
  EXPECT_EQ(q.prior.hi, p.prior.hi);
  SolveOptions opt;
  opt.grid.grid.curve_points = 0;
  const Posterior g = grid_posterior(p, opt.grid.grid);
  EXPECT_NEAR(solve(site, opt).parameters[0].median, g.median, 1e-9);   // Fr moved by an ulp
}

// The adaptive rule is adaptive_grid_posterior, to the last bit.
TEST(Solve, TheAdaptiveRuleIsTheAdaptiveGrid) {
  const SiteProblem site = test::phobos_site(40.0, 0.0, 0.02, 0.01);
  SolveOptions opt;
  opt.grid_rule = GridRule::adaptive;
  const SitePosterior s = solve(site, opt);
  AdaptiveGridOptions a;
  a.grid = opt.grid.grid;
  const SitePosterior d = adaptive_grid_posterior(JointModel(site), a);
  EXPECT_EQ(s.parameters[0].median, d.parameters[0].median);
  EXPECT_EQ(s.parameters[0].ci68_lo, d.parameters[0].ci68_lo);
  EXPECT_EQ(s.parameters[0].ci68_hi, d.parameters[0].ci68_hi);
}

// Every method's answer in the one summary: a named method, the truth inside its 95 % interval
// on noise-free data, the method's own diagnostics.
TEST(Solve, EveryMethodAnswersInTheCommonSummary) {
  const SiteProblem site = test::phobos_site(30.0, 0.0, 0.0, 0.02);
  for (Method m : {Method::grid, Method::mcmc, Method::lsq}) {
    SolveOptions opt;
    opt.method = m;
    opt.seed = 7;
    McmcPosterior chain;
    const SitePosterior s = solve(site, opt, &chain);
    ASSERT_EQ(s.parameters.size(), 1u) << method_name(m);
    EXPECT_EQ(s.method, method_name(m));
    EXPECT_EQ(s.parameters[0].name, "friction_angle");
    EXPECT_LT(s.parameters[0].ci95_lo, 30.0) << method_name(m);
    EXPECT_GT(s.parameters[0].ci95_hi, 30.0) << method_name(m);
    EXPECT_GT(s.evaluations, 0) << method_name(m);
    if (m == Method::mcmc) {
      EXPECT_FALSE(chain.chain.samples.empty());   // kept for a samples file
      EXPECT_FALSE(s.diagnostics.empty());
    }
    if (m == Method::lsq) {
      ASSERT_EQ(s.diagnostics.size(), 1u);
      EXPECT_EQ(s.diagnostics[0].name, "condition_number");
    }
  }
}

// Both parameters from one depth cannot be separated: every method says so, once.
TEST(Solve, BothFromOneDepthIsDegenerateByEveryMethod) {
  SiteProblem site = test::phobos_site(30.0, 0.0, 0.0, 0.05);
  site.solve_for = FreeSet::both;
  for (Method m : {Method::grid, Method::mcmc, Method::lsq}) {
    SolveOptions opt;
    opt.method = m;
    opt.mcmc.steps = 2000;   // a short chain: only the flag is looked at
    const SitePosterior s = solve(site, opt);
    EXPECT_TRUE(s.caveats.has(util::Flag::degenerate)) << method_name(m);
    int lines = 0;
    for (const auto& msg : s.caveats.messages()) lines += msg.rfind("degenerate:", 0) == 0;
    EXPECT_EQ(lines, 1) << method_name(m);
  }
}

TEST(Solve, InvalidOptionsAreRefusedBeforeAnyWork) {
  const SiteProblem site = test::phobos_site(30.0, 0.0, 0.0, 0.02);
  SolveOptions opt;
  opt.method = Method::mcmc;
  opt.mcmc.walkers = 3;
  EXPECT_THROW(solve(site, opt), std::invalid_argument);
  EXPECT_NE(opt.check(), "");
  opt.method = Method::lsq;
  opt.lsq.max_iterations = 0;
  EXPECT_THROW(solve(site, opt), std::invalid_argument);
  // Every grid checks its options where it is called, whoever calls it.
  SolveOptions grid;
  grid.grid.grid.panels = 0;
  EXPECT_NE(grid.check().find("panels must lie in [1, max_panels]"), std::string::npos);
  EXPECT_THROW(solve(site, grid), std::invalid_argument);
  EXPECT_THROW(grid_posterior(single_impact_problem(site), grid.grid.grid), std::invalid_argument);
  grid.grid_rule = GridRule::adaptive;
  EXPECT_THROW(solve(site, grid), std::invalid_argument);
  SiteGridOptions s;
  s.coarse_2d = 2;
  EXPECT_THROW(site_grid_posterior(JointModel(site), s), std::invalid_argument);
}

}  // namespace
}  // namespace regolith::inversion
