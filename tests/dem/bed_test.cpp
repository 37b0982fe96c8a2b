#include "regolith/dem/bed.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

namespace regolith::dem {
namespace {

// A bed small enough for every CI run (about 250 beads).
Scene tiny_scene() {
  Scene s = small_scene();
  s.container_diameter_m = 0.08;
  s.bed_depth_m = 0.04;
  return s;
}

const Bed& tiny_bed() {
  static const Bed bed = [] {
    PrepareOptions o;
    o.seed = 3;
    return prepare_bed(tiny_scene(), o);
  }();
  return bed;
}

TEST(PrepareBed, SettlesToARestingBedOfTheAnnouncedSize) {
  const Bed& b = tiny_bed();
  EXPECT_TRUE(b.settled);
  EXPECT_EQ(b.beads.size(), tiny_scene().bead_count());
  // The fill reaches the target depth within two bead diameters (the guess of the packing).
  EXPECT_NEAR(b.measures.surface_mean_m, tiny_scene().bed_depth_m, 0.02);
  EXPECT_GT(b.measures.surface_top_m, b.measures.surface_mean_m);
  // Overlaps of a settled 1 g bed of E = 5e7 Pa beads stay far below 1 % of a diameter.
  EXPECT_LT(b.measures.mean_overlap_ratio, 1e-2);
  for (std::size_t i = 0; i < b.beads.size(); ++i) {
    ASSERT_GT(b.beads.z[i], 0.0);
    ASSERT_LT(std::hypot(b.beads.x[i], b.beads.y[i]), 0.04);
  }
}

TEST(PrepareBed, SameSeedSameBedAndTheFileRoundTrips) {
  PrepareOptions o;
  o.seed = 3;
  const Bed again = prepare_bed(tiny_scene(), o);
  EXPECT_EQ(again.beads.z, tiny_bed().beads.z);
  const std::string text = serialize_bed(tiny_bed());
  const Bed back = parse_bed(text);
  EXPECT_EQ(back.beads.x, tiny_bed().beads.x);
  EXPECT_EQ(back.beads.r, tiny_bed().beads.r);
  EXPECT_EQ(back.scene.contact.bead.youngs_modulus_Pa, tiny_bed().scene.contact.bead.youngs_modulus_Pa);
  EXPECT_EQ(serialize_bed(back), text);
}

TEST(BedFile, DamageAndWrongVersionAreRejected) {
  Bed quick;   // a valid bed without a preparation
  quick.scene = tiny_scene();
  for (int i = 0; i < 5; ++i) quick.beads.add({0.011 * i - 0.022, 0.0, 0.005}, 0.005);
  std::string text = serialize_bed(quick);
  EXPECT_EQ(parse_bed(text).beads.x, quick.beads.x);
  std::string damaged = text;
  damaged[damaged.size() - 3] = damaged[damaged.size() - 3] == '1' ? '2' : '1';
  EXPECT_THROW(
      {
        try {
          parse_bed(damaged);
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos);
          throw;
        }
      },
      std::runtime_error);
  std::string v3 = text;
  v3.replace(v3.find("bed v1"), 6, "bed v3");
  EXPECT_THROW(parse_bed(v3), std::runtime_error);
  // A prepared bed relabelled version 2 (a resumable checkpoint) lacks what version 2 carries.
  std::string v2 = text;
  v2.replace(v2.find("bed v1"), 6, "bed v2");
  EXPECT_THROW(parse_bed(v2), std::runtime_error);
  EXPECT_THROW(parse_bed("hello"), std::runtime_error);
  // A consistent file (checksum recomputed) with a seed that is not a number: named, not a crash.
  const std::size_t body_at = text.find('\n', text.find("# checksum")) + 1;
  std::string body = text.substr(body_at);
  const std::size_t seed_at = body.find("\nseed = ") + 1;
  body.replace(seed_at, body.find('\n', seed_at) - seed_at, "seed = x1");
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(body)));
  const std::string bad_seed = "# regolith dem bed v1\n# checksum = fnv1a64:" + std::string(hex) + "\n" + body;
  try {
    parse_bed(bad_seed);
    ADD_FAILURE() << "a non-numeric seed was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("seed = 'x1'"), std::string::npos) << e.what();
  }
}

TEST(PrepareBed, PackingFractionOfGlassBeads) {
  // The packing fraction needs a bed deeper and wider than the other tests' (2,873 beads, a 20 cm
  // container with 8 cm of beads, two seeds: about 30 s in Release, the CI's few-thousand-bead
  // scene at 1 g); instrumented it would take many minutes.
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "not under the sanitizers";
#endif
  Scene s = small_scene();
  s.container_diameter_m = 0.2;
  s.bed_depth_m = 0.08;
  for (std::uint64_t seed : {5u, 6u}) {
    PrepareOptions o;
    o.seed = seed;
    const Bed b = prepare_bed(s, o);
    EXPECT_TRUE(b.settled);
    // The range expected of poured glass beads (about 0.58-0.64).
    EXPECT_GT(b.measures.packing_fraction, 0.58) << "seed " << seed;
    EXPECT_LT(b.measures.packing_fraction, 0.64) << "seed " << seed;
  }
}

}  // namespace
}  // namespace regolith::dem
