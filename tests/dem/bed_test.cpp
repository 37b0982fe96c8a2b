#include "regolith/dem/bed.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "bed_file_text.h"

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

// A valid bed without a preparation: five beads in a row on the floor.
Bed quick_bed() {
  Bed quick;
  quick.scene = tiny_scene();
  for (int i = 0; i < 5; ++i) quick.beads.add({0.011 * i - 0.022, 0.0, 0.005}, 0.005);
  return quick;
}

using testing::body_of;
using testing::with_checksum;

std::string reason(const std::string& text) {
  try {
    parse_bed(text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "accepted";
}

// The quick bed's body with its bead row k (0-based) replaced.
std::string with_row(int k, const std::string& row) {
  std::string body = body_of(serialize_bed(quick_bed()));
  std::size_t at = body.find("x,y,z,r,vx,vy,vz,wx,wy,wz\n") + 26;
  for (int i = 0; i < k; ++i) at = body.find('\n', at) + 1;
  body.replace(at, body.find('\n', at) - at, row);
  return body;
}

TEST(BedFile, DamageAndWrongVersionAreRejected) {
  const Bed quick = quick_bed();
  std::string text = serialize_bed(quick);
  EXPECT_EQ(parse_bed(text).beads.x, quick.beads.x);
  std::string damaged = text;
  damaged[damaged.size() - 3] = damaged[damaged.size() - 3] == '1' ? '2' : '1';
  EXPECT_NE(reason(damaged).find("checksum mismatch"), std::string::npos) << reason(damaged);
  std::string v6 = text;
  v6.replace(v6.find("bed v3"), 6, "bed v6");
  EXPECT_NE(reason(v6).find("version 6 is not supported; this build reads versions 1 to 5"), std::string::npos)
      << reason(v6);
  // A prepared bed relabelled a resumable checkpoint lacks what a checkpoint carries.
  EXPECT_NE(reason(with_checksum(4, body_of(text))).find("needs the key projectile"), std::string::npos);
  EXPECT_NE(reason(with_checksum(5, body_of(text))).find("key simulated_steps missing"), std::string::npos)
      << reason(with_checksum(5, body_of(text)));
  EXPECT_NE(reason(with_checksum(2, body_of(text))).find("needs the key projectile"), std::string::npos);
  EXPECT_EQ(bed_file_version(with_checksum(2, body_of(text))), 2);
  EXPECT_EQ(bed_file_version("# regolith dem bed v7\n"), 0);
  EXPECT_EQ(bed_file_version("hello"), 0);
  EXPECT_THROW(parse_bed("hello"), std::runtime_error);
  // A consistent file (checksum recomputed) with a seed that is not a number: named, not a crash.
  std::string body = body_of(text);
  const std::size_t seed_at = body.find("\nseed = ") + 1;
  body.replace(seed_at, body.find('\n', seed_at) - seed_at, "seed = x1");
  EXPECT_NE(reason(with_checksum(3, body)).find("seed = 'x1'"), std::string::npos) << reason(with_checksum(3, body));
}

TEST(BedFile, ChecksumIsFnv1a64WithItsOffsetBasisFromVersion3On) {
  // The reference values of FNV-1a 64 (the empty string gives the offset basis itself).
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(bed_checksum("a", 3), fnv1a64("a"));
  EXPECT_EQ(bed_checksum("a", 4), fnv1a64("a"));
  // Versions 1 and 2 keep the basis they were written with, a digit short.
  EXPECT_EQ(bed_checksum("", 1), 1469598103934665603ull);
  EXPECT_EQ(bed_checksum("", 2), 1469598103934665603ull);
  // A new file is version 3 with the corrected checksum.
  const std::string text = serialize_bed(quick_bed());
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(body_of(text))));
  EXPECT_EQ(text.substr(0, text.find(body_of(text))),
            "# regolith dem bed v3\n# checksum = fnv1a64:" + std::string(hex) + "\n");
}

TEST(BedFile, OlderVersionsStillReadWithTheirOwnChecksum) {
  const Bed quick = quick_bed();
  const std::string body = body_of(serialize_bed(quick));
  // A version 1 file as an older build wrote it: the same body, the old basis.
  const Bed v1 = parse_bed(with_checksum(1, body));
  EXPECT_EQ(v1.beads.x, quick.beads.x);
  EXPECT_EQ(serialize_bed(v1).rfind("# regolith dem bed v3\n", 0), 0u);   // written back as 3
  // Version 1 with the new checksum (or 3 with the old) is a damaged file.
  std::string mixed = with_checksum(3, body);
  mixed.replace(mixed.find("bed v3"), 6, "bed v1");
  EXPECT_NE(reason(mixed).find("checksum mismatch"), std::string::npos) << reason(mixed);

  // A resumable checkpoint, written as version 4, read as an older build's version 2.
  ImpactCheckpoint cp;
  cp.bed = quick;
  Body p;
  p.pos = {0.0, 0.0, 0.05}, p.vel = {0.0, 0.0, -0.5}, p.radius_m = 0.02, p.mass_kg = cp.bed.scene.projectile_mass_kg;
  cp.bed.scene.projectile_diameter_m = 0.04;
  cp.projectile = p;
  cp.time_s = 1e-3;
  ContactState c;
  c.steps = 120;
  c.force.assign(cp.bed.beads.size(), Vec3{0.0, 0.0, -1e-3});
  c.torque.assign(cp.bed.beads.size(), Vec3{});
  c.bead_floor.push_back({2, {1e-7, 0.0, 0.0}});
  cp.contacts = c;
  ImpactProgress m;
  m.velocity_mps = 0.5, m.time_cap_s = 1.0, m.time_step_s = 1e-5, m.status = ImpactStatus::interrupted;
  m.trace = {{0.0, 0.0, 0.5, 9.81}, {1e-4, 5e-5, 0.5, 9.0}};
  cp.impact = m;
  const std::string v4 = serialize_checkpoint(cp);
  EXPECT_EQ(v4.rfind("# regolith dem bed v4\n", 0), 0u);
  const ImpactCheckpoint v2 = parse_checkpoint(with_checksum(2, body_of(v4)));
  EXPECT_EQ(v2.contacts.bead_floor.size(), 1u);
  EXPECT_EQ(v2.impact.trace.size(), 2u);
  EXPECT_EQ(serialize_checkpoint(v2), v4);

  // A version 1 impact checkpoint (the projectile only, before contact springs were kept) reads as
  // the bed it holds, and is refused as a checkpoint with the reason.
  std::string v1_checkpoint = body_of(v4);
  v1_checkpoint = v1_checkpoint.substr(0, v1_checkpoint.find("simulated_steps = ")) +
                  v1_checkpoint.substr(v1_checkpoint.find("beads = "));
  v1_checkpoint = v1_checkpoint.substr(0, v1_checkpoint.find("bead_forces = "));
  EXPECT_EQ(parse_bed(with_checksum(1, v1_checkpoint)).beads.x, quick.beads.x);
  try {
    parse_checkpoint(with_checksum(1, v1_checkpoint));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a version 1 checkpoint (no contact springs)"), std::string::npos) << e.what();
  }
}

TEST(BedFile, CrlfLineEndsReadAsTheFileWritten) {
  const std::string text = serialize_bed(quick_bed());
  std::string crlf;
  for (char ch : text) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  EXPECT_EQ(parse_bed(crlf).beads.z, quick_bed().beads.z);   // was "version 1\r is not supported"
}

TEST(BedFile, EveryBeadRowIsValidatedLikeAnyOtherInput) {
  // Each of these passed the checksum and reached the engine: a segfault in the neighbour lists,
  // "cannot create std::vector larger than max_size()", a run to the time cap writing NaN cells.
  auto check = [](const std::string& row, const std::string& want) {
    const std::string r = reason(with_checksum(3, with_row(2, row)));
    EXPECT_NE(r.find(want), std::string::npos) << row << ": " << r;
  };
  check("0,0,0.005,1e-320,0,0,0,0,0,0", "bead row 3: r = 1e-320 m is out of range; accepted: 0.00475 to 0.00525 m");
  check("-inf,0,0.005,0.005,0,0,0,0,0,0", "bead row 3: x = -inf is not finite");
  check("0,0,0.005,0.005,0,0,inf,0,0,0", "bead row 3: vz = inf is not finite");
  check("0,0,nan,0.005,0,0,0,0,0,0", "bead row 3: z = nan is not finite");
  check("0,0,0.005,0.005,0,0,-2e3,0,0,0", "bead row 3 moves or spins faster than 1000 m/s");
  check("0,0,0.005,0.005,0,0,0,1e9,0,0", "bead row 3 moves or spins faster than 1000 m/s");
  check("0.039,0,0.005,0.005,0,0,0,0,0,0", "bead row 3 at x = 0.039, y = 0 m lies outside the container (radius 0.04 m)");
  check("0,0,-0.01,0.005,0,0,0,0,0,0", "bead row 3 at z = -0.01 m is out of range");
  check("0,0,1e9,0.005,0,0,0,0,0,0", "bead row 3 at z = 1e+09 m is out of range");
  // A row repeated (bead 4 = bead 3), and a bead half inside its neighbour.
  check("0.011,0,0.005,0.005,0,0,0,0,0,0", "bead rows 3 and 4 overlap by more than 0.2 of a radius");
  check("0.004,0,0.005,0.005,0,0,0,0,0,0", "bead rows 3 and 4 overlap");
  // A soft contact's overlap is fine: a micron into the floor and into its neighbour.
  EXPECT_EQ(reason(with_checksum(3, with_row(2, "0.000001,0,0.004999,0.005,0,0,0,0,0,0"))), "accepted");
}

TEST(BedFile, TheRowCountIsTheAnnouncedOne) {
  const std::string body = body_of(serialize_bed(quick_bed()));
  // A row past `beads = 5` was ignored.
  const std::string extra = with_checksum(3, body + "0.03,0,0.005,0.005,0,0,0,0,0,0\n");
  EXPECT_NE(reason(extra).find("unexpected line after the 5 bead rows announced by 'beads = 5'"), std::string::npos)
      << reason(extra);
  std::string fewer = body;
  fewer.replace(fewer.find("beads = 5"), 9, "beads = 6");
  EXPECT_NE(reason(with_checksum(3, fewer)).find("6 beads announced, 5 found"), std::string::npos);
  for (const char* n : {"beads = 1e300", "beads = -1", "beads = 2.5", "beads = 0"}) {
    std::string bad = body;
    bad.replace(bad.find("beads = 5"), 9, n);
    EXPECT_NE(reason(with_checksum(3, bad)).find("is out of range: a whole number in [1, 1e+07]"), std::string::npos)
        << n << ": " << reason(with_checksum(3, bad));
  }
}

TEST(BedFile, TheSceneIsCheckedBeforeTheRows) {
  std::string body = body_of(serialize_bed(quick_bed()));
  const std::size_t at = body.find("bead_diameter_m = ");
  body.replace(at, body.find('\n', at) - at, "bead_diameter_m = 1e-320");
  EXPECT_NE(reason(with_checksum(3, body)).find("bead_diameter_m = 1e-320 is out of range; accepted: 1e-05 to 10 m"),
            std::string::npos)
      << reason(with_checksum(3, body));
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
