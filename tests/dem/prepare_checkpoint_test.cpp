// A bed preparation interrupted and resumed (bed file v5): the bed is the one of the run never
// interrupted, bit for bit, wherever the interruptions fall; what cannot be resumed is refused.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "bed_file_text.h"
#include "regolith/dem/bed.h"

namespace regolith::dem {
namespace {

// 97 beads relaxed in two stages to 2 m/s^2: 0.7 s of simulated time, half a second of CPU.
Scene few_beads() {
  Scene s = small_scene();
  s.container_diameter_m = 0.06;
  s.bed_depth_m = 0.03;
  return s;
}

PrepareOptions options() {
  PrepareOptions o;
  o.gravity_mps2 = 2.0;
  o.seed = 5;
  o.threads = 1;
  // The bits are what is tested, not the relaxation: stages that end at 1e-4 m g d (at 1e-6 a
  // bed this small rattles on to the stage's time cap) keep each run below a second.
  o.relax_kinetic_threshold = 1e-4;
  return o;
}

// The phase of every chunk of the uninterrupted run, and its bed.
struct FullRun {
  Bed bed;
  std::vector<std::string> phases;
};
const FullRun& full_run() {
  static const FullRun run = [] {
    FullRun r;
    PrepareOptions o = options();
    o.progress = [&](const std::string& phase, double) { r.phases.push_back(phase); };
    r.bed = prepare_bed(few_beads(), o);
    return r;
  }();
  return run;
}

// The first chunk (0-based) of the uninterrupted run whose phase starts with `prefix`.
std::size_t first_chunk_of(const std::string& prefix) {
  const auto& p = full_run().phases;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p[k].rfind(prefix, 0) == 0) return k;
  ADD_FAILURE() << "no chunk of " << prefix;
  return 0;
}

// A run (new or resumed) interrupted as SIGINT does it, after `chunks` more chunks; its checkpoint
// through the file text, as the command writes and reads it.
std::optional<PrepareCheckpoint> interrupted_after(std::size_t chunks, PrepareOptions o,
                                                   const std::optional<PrepareCheckpoint>& from) {
  std::atomic<bool> stop{false};
  std::size_t seen = 0;
  std::optional<PrepareCheckpoint> cp;
  o.interrupt = &stop;
  o.progress = [&](const std::string&, double) {
    if (++seen == chunks) stop.store(true);
  };
  o.checkpoint = [&](const PrepareCheckpoint& c) { cp = parse_prepare_checkpoint(serialize_prepare_checkpoint(c)); };
  const Bed b = from ? resume_preparation(*from, o) : prepare_bed(few_beads(), o);
  EXPECT_TRUE(b.interrupted);
  EXPECT_FALSE(b.settled);   // an interrupted bed is never called settled
  return cp;
}

void expect_same_bed(const Bed& a, const Bed& b) {
  EXPECT_EQ(a.beads.x, b.beads.x);
  EXPECT_EQ(a.beads.z, b.beads.z);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.settle_time_s, b.settle_time_s);
  EXPECT_EQ(a.settled, b.settled);
  EXPECT_EQ(serialize_bed(a), serialize_bed(b));   // every key and row, measures and method included
  ASSERT_EQ(a.stages.size(), b.stages.size());   // the stages' record, not in the file
  for (std::size_t k = 0; k < a.stages.size(); ++k) {
    EXPECT_EQ(a.stages[k].gravity_mps2, b.stages[k].gravity_mps2);
    EXPECT_EQ(a.stages[k].simulated_s, b.stages[k].simulated_s);
    EXPECT_EQ(a.stages[k].kinetic_ratio, b.stages[k].kinetic_ratio);
    EXPECT_EQ(a.stages[k].at_cap, b.stages[k].at_cap);
  }
}

TEST(PrepareStages, EachStageSaysHowItEndedAndTheStagesMakeTheWholeRun) {
  const Bed& b = full_run().bed;
  const std::vector<double> g = preparation_stages(9.81, 2.0, 3.0);
  ASSERT_EQ(b.stages.size(), g.size());
  double total_s = 0.0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_EQ(b.stages[k].gravity_mps2, g[k]);
    EXPECT_FALSE(b.stages[k].at_cap);   // a settled bed: every stage met its threshold
    EXPECT_LT(b.stages[k].kinetic_ratio, 1.0);
    EXPECT_GT(b.stages[k].kinetic_ratio, 0.0);
    total_s += b.stages[k].simulated_s;
  }
  // The stages follow each other: their durations sum to the run's time, to the rounding of the
  // differences of a clock of some 1e5 additions.
  EXPECT_NEAR(total_s, b.settle_time_s, 1e-9);
  // A cap below every stage's minimum time: each stage runs to it, to within one chunk.
  PrepareOptions o = options();
  o.max_settle_time_s = 0.02;
  const Bed capped = prepare_bed(few_beads(), o);
  EXPECT_FALSE(capped.settled);
  ASSERT_EQ(capped.stages.size(), g.size());
  const double chunk_s = 200 * time_step_s(few_beads(), 1.0);
  for (const PrepareStage& st : capped.stages) {
    EXPECT_TRUE(st.at_cap);
    EXPECT_GE(st.simulated_s, o.max_settle_time_s);
    EXPECT_LT(st.simulated_s, o.max_settle_time_s + chunk_s + 1e-12);   // the decision falls between chunks
  }
}

TEST(PrepareStages, EqualRatiosOfAtMostTheFactorFromTheSettlingGravityToTheTarget) {
  // 9.81 to 0.1 m/s^2: a ratio of 98.1 needs ceil(log 98.1 / log 3) = 5 stages of 98.1^(1/5) = 2.50.
  const std::vector<double> g = preparation_stages(9.81, 0.1, 3.0);
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(g.front(), 9.81);
  for (std::size_t i = 1; i < g.size(); ++i)
    EXPECT_NEAR(g[i - 1] / g[i], std::pow(98.1, 0.2), 1e-12);   // rounding of pow only
  EXPECT_NEAR(g.back(), 0.1, 1e-15);
  EXPECT_EQ(preparation_stages(9.81, 9.81, 3.0).size(), 1u);   // no relaxation at 1 g
  EXPECT_EQ(preparation_stages(9.81, 3.27, 3.0).size(), 2u);   // a ratio of exactly 3: one stage
  EXPECT_THROW(preparation_stages(9.81, 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(preparation_stages(9.81, 1e-300, 1.0001), std::invalid_argument);   // over 1000 stages
  EXPECT_THROW(preparation_stages(9.81, -1.0, 3.0), std::invalid_argument);
}

TEST(PrepareCheckpoint, APreparationInterruptedThriceEndsBitwiseAsTheUninterruptedOne) {
  const FullRun& full = full_run();
  ASSERT_TRUE(full.bed.settled);
  ASSERT_NE(full.bed.method.find("relaxed in 2 stage(s)"), std::string::npos) << full.bed.method;
  // In the settling stage; at the very end of the first relaxation stage (the interrupt is seen
  // at the second's first decision, before its first chunk); inside the second.
  const std::size_t stage2 = first_chunk_of("stage 2/3"), stage3 = first_chunk_of("stage 3/3");
  ASSERT_GT(stage2, 20u);
  ASSERT_LT(stage3 + 3, full.phases.size());
  const auto cp1 = interrupted_after(20, options(), std::nullopt);
  ASSERT_TRUE(cp1);
  EXPECT_EQ(cp1->prepare.stage, 0);
  EXPECT_EQ(cp1->prepare.segments, 1);
  EXPECT_EQ(cp1->contacts.steps, 20 * 200);
  const auto cp2 = interrupted_after(stage3 - 20, options(), cp1);
  ASSERT_TRUE(cp2);
  EXPECT_EQ(cp2->prepare.stage, 2);
  EXPECT_EQ(cp2->prepare.stage_start_s, cp2->time_s);   // the stage had begun, no chunk run
  EXPECT_EQ(cp2->prepare.segments, 2);
  EXPECT_TRUE(cp1->prepare.done.empty());
  ASSERT_EQ(cp2->prepare.done.size(), 2u);   // settling and the first relaxation, as they ended
  EXPECT_EQ(cp2->prepare.done[1].kinetic_ratio, full.bed.stages[1].kinetic_ratio);
  EXPECT_FALSE(cp2->contacts.bead_bead.empty());   // the springs of a bed at rest, carried
  const auto cp3 = interrupted_after(3, options(), cp2);
  ASSERT_TRUE(cp3);
  EXPECT_EQ(cp3->prepare.stage, 2);
  EXPECT_EQ(cp3->contacts.steps, cp2->contacts.steps + 3 * 200);
  // The last segment at another thread count: the bits do not depend on it.
  PrepareOptions two = options();
  two.threads = 2;
  const Bed last = resume_preparation(*cp3, two);
  EXPECT_FALSE(last.interrupted);
  expect_same_bed(last, full.bed);
  EXPECT_EQ(last.segments, 4);
  EXPECT_GE(last.wall_s, cp3->prepare.wall_s);   // the segments' wall times add up
}

TEST(PrepareCheckpoint, PeriodicCheckpointsLeaveTheRunAsItWasAndEachResumesIt) {
  PrepareOptions o = options();
  o.checkpoint_interval_s = 1e-12;   // one at every decision between two chunks
  int seen = 0;
  std::optional<PrepareCheckpoint> kept;
  o.checkpoint = [&](const PrepareCheckpoint& c) {
    if (++seen == 60) kept = c;
  };
  const Bed b = prepare_bed(few_beads(), o);
  expect_same_bed(b, full_run().bed);
  EXPECT_GT(seen, 60);
  ASSERT_TRUE(kept);
  const std::string text = serialize_prepare_checkpoint(*kept);
  EXPECT_EQ(bed_file_version(text), Bed::kPrepareCheckpointVersion);
  EXPECT_EQ(serialize_prepare_checkpoint(parse_prepare_checkpoint(text)), text);   // round trip, bitwise
  expect_same_bed(resume_preparation(parse_prepare_checkpoint(text), options()), full_run().bed);
}

TEST(PrepareCheckpoint, WhatCannotBeResumedIsRefusedByName) {
  const auto cp = interrupted_after(first_chunk_of("stage 2/3") + 2, options(), std::nullopt);
  ASSERT_TRUE(cp);
  const std::string text = serialize_prepare_checkpoint(*cp);
  auto reason = [](auto parse, const std::string& t) -> std::string {
    try {
      parse(t);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "accepted";
  };
  // Each reader names the kind of file it was given.
  EXPECT_NE(reason(parse_bed, text).find("a bed being prepared, not a prepared bed: dem prepare --resume"),
            std::string::npos);
  EXPECT_NE(reason(parse_checkpoint, text).find("not a resumable impact checkpoint: a bed being prepared"),
            std::string::npos);
  EXPECT_NE(reason(parse_prepare_checkpoint, serialize_bed(full_run().bed)).find("not a preparation checkpoint"),
            std::string::npos);
  // Edited keys, the checksum made to match: named.
  using testing::with_key;
  EXPECT_NE(reason(parse_prepare_checkpoint, with_key(text, "prepare_settled", "maybe")).find("prepare_settled = maybe"),
            std::string::npos);
  EXPECT_NE(reason(parse_prepare_checkpoint, with_key(text, "prepare_stage_factor", "1")).find("stage_factor must be > 1"),
            std::string::npos);
  // A factor a hair above 1 would ask for billions of stages.
  EXPECT_NE(reason(parse_prepare_checkpoint, with_key(text, "prepare_stage_factor", "1.0000000001")).find("at most 1000 stages"),
            std::string::npos);
  EXPECT_NE(reason(parse_prepare_checkpoint, with_key(text, "prepare_stage_start_s", "1e3")).find("prepare_stage_start_s"),
            std::string::npos);
  EXPECT_NE(reason(parse_prepare_checkpoint, with_key(text, "prepare_segments", "0")).find("prepare_segments = 0"),
            std::string::npos);
  // A file cut after its bead rows lacks the contact sections.
  const std::string cut = testing::with_checksum(
      5, testing::body_of(text).substr(0, testing::body_of(text).find("bead_forces = ")));
  EXPECT_NE(reason(parse_prepare_checkpoint, cut).find("section 'bead_forces = N' missing"), std::string::npos);
  // The finished stages' record: one row a stage before the current, at_cap 0 or 1.
  const std::string body = testing::body_of(text);
  const std::size_t rows_at = body.find("prepare_stages_done = ");
  ASSERT_NE(rows_at, std::string::npos);
  ASSERT_EQ(cp->prepare.done.size(), 1u);   // in the second stage
  const std::string one_row = body.substr(body.find('\n', body.find('\n', rows_at) + 1) + 1);
  EXPECT_NE(reason(parse_prepare_checkpoint,
                   testing::with_checksum(5, body.substr(0, rows_at) + "prepare_stages_done = 2\n" +
                                                 "gravity_mps2,simulated_s,kinetic_ratio,at_cap\n" + one_row + one_row))
                .find("prepare_stages_done has 2 rows, but the preparation is in stage 2"),
            std::string::npos);
  std::string two = one_row;
  two.replace(two.rfind(','), std::string::npos, ",2\n");
  EXPECT_NE(reason(parse_prepare_checkpoint,
                   testing::with_checksum(5, body.substr(0, rows_at) + "prepare_stages_done = 1\n" +
                                                 "gravity_mps2,simulated_s,kinetic_ratio,at_cap\n" + two))
                .find("at_cap 0 or 1"),
            std::string::npos);
  // A version 5 file written before the record was kept ends at the springs: it resumes to the
  // same bed, with the stages it ran itself recorded.
  const PrepareCheckpoint legacy = parse_prepare_checkpoint(testing::with_checksum(5, body.substr(0, rows_at)));
  EXPECT_TRUE(legacy.prepare.done.empty());
  const Bed resumed = resume_preparation(legacy, options());
  EXPECT_EQ(serialize_bed(resumed), serialize_bed(full_run().bed));
  EXPECT_EQ(resumed.stages.size(), full_run().bed.stages.size() - 1);
  // A consistent file whose state is not a run's.
  PrepareCheckpoint edited = *cp;
  edited.prepare.done.assign(2, cp->prepare.done[0]);   // more stages done than begun
  EXPECT_THROW(resume_preparation(edited, {}), std::invalid_argument);
  edited = *cp;
  edited.prepare.stage = 3;   // two relaxation stages: 0 to 2
  EXPECT_THROW(resume_preparation(edited, {}), std::invalid_argument);
  edited = *cp;
  ASSERT_FALSE(cp->contacts.bead_bead.empty());
  edited.bed.beads.z[cp->contacts.bead_bead[0].i] += 0.05;   // a spring now joins beads apart
  EXPECT_THROW(resume_preparation(edited, {}), std::invalid_argument);
  edited = *cp;
  edited.prepare.max_settle_time_s = 0.0;
  EXPECT_THROW(resume_preparation(edited, {}), std::invalid_argument);
}

}  // namespace
}  // namespace regolith::dem
