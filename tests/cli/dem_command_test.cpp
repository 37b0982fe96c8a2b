#include "regolith/cli/dem_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include "regolith/cli/errors.h"
#include "regolith/dem/bed.h"
#include "regolith/dem/impact.h"

namespace regolith::cli {
namespace {

struct Outcome {
  int rc;
  std::string out, err;
};

// As main() does: bad input is exit 2 with its message.
Outcome dem(std::vector<std::string> args) {
  std::ostringstream out, err;
  try {
    const int rc = dem_command(args, out, err);
    return {rc, out.str(), err.str()};
  } catch (const InputError& e) {
    return {kExitBadInput, out.str(), e.what()};
  }
}

std::string temp_path(const std::string& name) {
  return "/tmp/regolith_dem_test_" + std::to_string(::getpid()) + "_" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

const std::vector<std::string> kTinyScene{"--scene", "small", "--container-diameter", "0.08",
                                          "--bed-depth", "0.04", "--quiet"};

std::vector<std::string> with(std::vector<std::string> base, std::vector<std::string> extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

const std::string& tiny_bed_path() {
  static const std::string path = [] {
    const std::string p = temp_path("tiny.bed");
    const Outcome o = dem(with({"prepare", "--gravity", "9.81", "--out", p, "--format", "json"}, kTinyScene));
    EXPECT_EQ(o.rc, 0) << o.err;
    const auto j = nlohmann::json::parse(o.out);
    EXPECT_EQ(j["beads"].get<int>(), 230);
    EXPECT_TRUE(j["settled"].get<bool>());
    // Bead count, memory and a run-time estimate are announced before the run.
    EXPECT_NE(o.err.find("230 beads"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("memory ~"), std::string::npos);
    EXPECT_NE(o.err.find("estimate ~"), std::string::npos);
    return p;
  }();
  return path;
}

// A valid bed file without a preparation (a few beads on a grid), for the tests of rejections.
const std::string& quick_bed_path() {
  static const std::string path = [] {
    dem::Bed b;
    b.scene = dem::small_scene();
    for (int i = -2; i <= 2; ++i)
      for (int j = -2; j <= 2; ++j) b.beads.add({0.011 * i, 0.011 * j, 0.005}, 0.005);
    const std::string p = temp_path("quick.bed");
    std::ofstream(p) << dem::serialize_bed(b);
    return p;
  }();
  return path;
}

TEST(DemCommand, ImpactJsonCarriesTheContractKeysAndTheTraceIsV1) {
  const std::string trace = temp_path("trace.csv");
  const Outcome o = dem({"impact", "--bed", tiny_bed_path(), "--froude", "1", "--trace", trace, "--format",
                         "json", "--quiet"});
  ASSERT_EQ(o.rc, 0) << o.err;
  const auto j = nlohmann::json::parse(o.out);
  for (const char* k : {"z_stop", "t_stop", "a_peak", "particles", "steps", "wall_s", "particle_steps_per_s"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "stopped");
  EXPECT_EQ(j["particles"].get<int>(), 231);
  EXPECT_DOUBLE_EQ(j["froude"].get<double>(), 1.0);
  const std::string t = slurp(trace);
  EXPECT_EQ(t.rfind("# regolith trace v1\n", 0), 0u);
  EXPECT_NE(t.find("\n# gravity_mps2 = 9.81\n"), std::string::npos);
  EXPECT_NE(t.find("\n# diameter_m = 0.04\n"), std::string::npos);
  EXPECT_NE(t.find("\n# froude = 1\n"), std::string::npos);
  EXPECT_NE(t.find("\nt,z,v,a\n0,0,"), std::string::npos);
  std::remove(trace.c_str());
}

TEST(DemCommand, BadInputNamesTheField) {
  Outcome o = dem(with({"prepare", "--gravity", "-1", "--out", temp_path("x.bed")}, kTinyScene));
  EXPECT_EQ(o.rc, kExitBadInput);
  EXPECT_NE(o.err.find("--gravity = -1 is out of range"), std::string::npos) << o.err;
  o = dem({"impact", "--bed", quick_bed_path(), "--froude", "1", "--velocity", "1"});
  EXPECT_EQ(o.rc, kExitBadInput);
  EXPECT_NE(o.err.find("exactly one of --velocity"), std::string::npos);
  o = dem({"impact", "--bed", quick_bed_path(), "--froude", "30"});
  EXPECT_NE(o.err.find("--froude = 30 is out of range"), std::string::npos) << o.err;
  o = dem(with({"prepare", "--gravity", "1", "--restitution", "0", "--out", temp_path("x.bed")}, kTinyScene));
  EXPECT_NE(o.err.find("--restitution = 0 is out of range"), std::string::npos) << o.err;
  o = dem({"frobnicate"});
  EXPECT_EQ(o.rc, kExitBadInput);
  // Nothing was written for the rejected preparations.
  EXPECT_EQ(slurp(temp_path("x.bed")), "");
}

TEST(DemCommand, DamagedBedIsRejectedWithTheReason) {
  std::string text = slurp(quick_bed_path());
  text[text.size() - 2] = text[text.size() - 2] == '0' ? '1' : '0';
  const std::string p = temp_path("damaged.bed");
  std::ofstream(p) << text;
  const Outcome o = dem({"impact", "--bed", p, "--froude", "1"});
  EXPECT_EQ(o.rc, kExitBadInput);
  EXPECT_NE(o.err.find("checksum mismatch"), std::string::npos) << o.err;
  std::remove(p.c_str());
}

TEST(DemCommand, SweepWritesACalibrationTable) {
  const std::string csv = temp_path("sweep.csv");
  const Outcome o = dem(with({"sweep", "--froude", "0.5:1:2", "--gravity", "9.81", "--out", csv}, kTinyScene));
  ASSERT_EQ(o.rc, 0) << o.err;
  std::istringstream in(slurp(csv));
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("fr,z_stop_over_d,gravity_mps2,t_stop_scaled,z_stop,t_stop,a_peak", 0), 0u);
  int rows = 0;
  while (std::getline(in, row)) {
    ++rows;
    EXPECT_NE(row.find(",stopped,"), std::string::npos) << row;
  }
  EXPECT_EQ(rows, 2);
  std::remove(csv.c_str());
}

// A checkpoint of an impact on the tiny bed interrupted after `samples` samples, as SIGINT leaves
// it (the run's interrupt flag, set from its progress callback), written to a file.
std::string interrupted_checkpoint(const std::string& name, double velocity, std::uint64_t seed, int samples) {
  const dem::Bed bed = dem::parse_bed(slurp(tiny_bed_path()));
  std::atomic<bool> stop{false};
  int seen = 0;
  dem::ImpactOptions o;
  o.velocity_mps = velocity;
  o.seed = seed;
  o.interrupt = &stop;
  o.progress = [&](double, double, double, double) {
    if (++seen == samples) stop.store(true);
  };
  const dem::ImpactResult r = dem::run_impact(bed, o);
  EXPECT_EQ(r.status, dem::ImpactStatus::interrupted);
  const std::string p = temp_path(name);
  std::ofstream(p) << dem::serialize_checkpoint(*r.checkpoint);
  return p;
}

TEST(DemCommand, ResumedImpactReportsTheNumbersAndTraceOfTheUninterruptedRun) {
  const std::string trace_full = temp_path("full.csv"), trace_resumed = temp_path("resumed.csv");
  const Outcome full = dem({"impact", "--bed", tiny_bed_path(), "--velocity", "0.6", "--seed", "2", "--trace",
                            trace_full, "--format", "json", "--quiet"});
  ASSERT_EQ(full.rc, 0) << full.err;
  const std::string cp = interrupted_checkpoint("resume.checkpoint", 0.6, 2, 50);
  const Outcome resumed = dem({"impact", "--resume", cp, "--trace", trace_resumed, "--format", "json", "--quiet"});
  ASSERT_EQ(resumed.rc, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming " + cp + " (interrupted) at t = "), std::string::npos) << resumed.err;
  const auto a = nlohmann::json::parse(full.out), b = nlohmann::json::parse(resumed.out);
  EXPECT_EQ(a["status"], "stopped");
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [k, v] : a.items()) {
    if (k == "wall_s" || k == "particle_steps_per_s") continue;   // timings, not results
    EXPECT_EQ(b[k], v) << k;   // z_stop, t_stop, a_peak (through the telemetry layer), steps, ...
  }
  EXPECT_EQ(slurp(trace_resumed), slurp(trace_full));   // the whole trace from t = 0, byte for byte
  for (const std::string& f : {trace_full, trace_resumed, cp}) std::remove(f.c_str());
}

TEST(DemCommand, ResumeRefusesWhatItsCheckpointCarriesAndWhatCannotBeResumed) {
  const std::vector<std::vector<std::string>> refused{
      {"--bed", "x.bed"}, {"--velocity", "1"}, {"--froude", "1"}, {"--seed", "1"}, {"--time-cap", "0.1"}};
  for (const auto& flag : refused) {
    const Outcome o = dem({"impact", "--resume", "x.checkpoint", flag[0], flag[1]});
    EXPECT_EQ(o.rc, kExitBadInput) << flag[0];
    EXPECT_NE(o.err.find(flag[0] + " cannot be given with --resume"), std::string::npos) << o.err;
  }
  Outcome o = dem({"impact", "--resume", quick_bed_path()});
  EXPECT_EQ(o.rc, kExitBadInput);
  EXPECT_NE(o.err.find("--resume = " + quick_bed_path() + ": not a resumable checkpoint: a prepared bed"), std::string::npos)
      << o.err;
  // A damaged checkpoint: the checksum's reason, exit 2, and nothing written.
  const std::string cp = interrupted_checkpoint("damaged.checkpoint", 0.6, 1, 2);
  std::string text = slurp(cp);
  text[text.size() - 2] = text[text.size() - 2] == '0' ? '1' : '0';
  std::ofstream(cp) << text;
  const std::string trace = temp_path("never.csv");
  o = dem({"impact", "--resume", cp, "--trace", trace});
  EXPECT_EQ(o.rc, kExitBadInput);
  EXPECT_NE(o.err.find("--resume = " + cp + ": bed file: checksum mismatch"), std::string::npos) << o.err;
  EXPECT_EQ(slurp(trace), "");
  std::remove(cp.c_str());
}

// The tiny scene relaxed to 3 m/s^2 by the command (two stages below 1 g), and a checkpoint of the
// same preparation interrupted after 150 chunks of steps as SIGINT leaves it (the run's interrupt
// flag, set from its progress callback), on the scene the bed file names.
struct Preparation {
  std::string bed, checkpoint;
};
const Preparation& relaxed_preparation() {
  static const Preparation p = [] {
    Preparation r{temp_path("relaxed.bed"), temp_path("relaxed.checkpoint")};
    // Relaxed to 1e-4 m g d: at 1e-6 a bed this small rattles on to the stage's 5 s cap.
    const Outcome o = dem(with({"prepare", "--gravity", "3", "--relax-threshold", "1e-4", "--out", r.bed, "--threads", "1"},
                               kTinyScene));
    EXPECT_EQ(o.rc, 0) << o.err;
    // Beside the estimate, the bound: every stage at its cap.
    EXPECT_NE(o.err.find("at most 15 s simulated with every one of the 3 stages at its 5 s cap"), std::string::npos)
        << o.err;
    dem::PrepareOptions po;
    po.gravity_mps2 = 3.0;
    po.relax_kinetic_threshold = 1e-4;
    po.threads = 1;
    std::atomic<bool> stop{false};
    int seen = 0;
    po.interrupt = &stop;
    po.progress = [&](const std::string&, double) {
      if (++seen == 150) stop.store(true);
    };
    std::optional<dem::PrepareCheckpoint> cp;
    po.checkpoint = [&](const dem::PrepareCheckpoint& c) { cp = c; };
    EXPECT_TRUE(dem::prepare_bed(dem::parse_bed(slurp(r.bed)).scene, po).interrupted);
    EXPECT_TRUE(cp.has_value());
    if (cp) std::ofstream(r.checkpoint) << dem::serialize_prepare_checkpoint(*cp);
    return r;
  }();
  return p;
}

TEST(DemCommand, AResumedPreparationWritesTheBedOfTheUninterruptedRunByteForByte) {
  const Preparation& p = relaxed_preparation();
  const std::string bed = temp_path("resumed.bed");
  const Outcome o = dem({"prepare", "--resume", p.checkpoint, "--out", bed, "--threads", "2", "--format", "json", "--quiet"});
  ASSERT_EQ(o.rc, 0) << o.err;
  EXPECT_EQ(slurp(bed), slurp(p.bed));   // at another thread count, too
  EXPECT_NE(o.err.find("resuming " + p.checkpoint + " in stage 1 of 3 at t = "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("prepare resumed (at most)"), std::string::npos) << o.err;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["out"], bed);
  EXPECT_EQ(j["segments"], 2);
  EXPECT_EQ(j["checkpoints_written"], 0);   // none due within 10 minutes
  EXPECT_TRUE(j["checkpoint"].is_null());
  EXPECT_TRUE(j["settled"].get<bool>());
  EXPECT_GT(j["wall_s"].get<double>(), 0.0);
  EXPECT_FALSE(slurp(p.checkpoint).empty());   // the file resumed, not rewritten, stays
  std::remove(bed.c_str());
}

TEST(DemCommand, ABedNotSettledSaysWhichStagesRanToTheirCapAndHowFarFromTheThreshold) {
  const std::string bed = temp_path("capped.bed");
  // A cap far below every stage's minimum time: each stage runs to it.
  const std::vector<std::string> capped = with({"prepare", "--gravity", "2", "--out", bed, "--max-stage-time", "0.02"},
                                               kTinyScene);
  const std::size_t n = dem::preparation_stages(9.81, 2.0, 3.0).size();
  ASSERT_EQ(n, 3u);
  const Outcome o = dem(with(capped, {"--format", "json"}));
  ASSERT_EQ(o.rc, 0) << o.err;   // a bed at its caps is a result, with a warning
  EXPECT_NE(o.err.find("warning: 3 of 3 stages ran to their 0.02 s cap (--max-stage-time) before the kinetic-energy "
                       "threshold (at 9.81, 4.429, 2 m/s^2); the last ended at "),
            std::string::npos)
      << o.err;
  // A cap below the last stage's three grain free-fall times, 3 sqrt(0.01 m / 2 m/s^2) = 0.212 s.
  EXPECT_NE(o.err.find("warning: --max-stage-time = 0.02 s is below the last stage's minimum of three grain "
                       "free-fall times (0.212 s at 2 m/s^2)"),
            std::string::npos)
      << o.err;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_FALSE(j["settled"].get<bool>());
  EXPECT_EQ(j["max_stage_time_s"], 0.02);
  ASSERT_EQ(j["stages"].size(), n);
  double total_s = 0.0;
  for (const auto& st : j["stages"]) {
    EXPECT_EQ(st["ended_by"], "time cap");
    EXPECT_GE(st["simulated_s"].get<double>(), 0.02);
    EXPECT_GT(st["kinetic_energy_over_threshold"].get<double>(), 0.0);
    total_s += st["simulated_s"].get<double>();
  }
  EXPECT_NEAR(total_s, j["settle_time_s"].get<double>(), 1e-9);   // the clock's rounding only
  // Table and CSV: one row (column) a stage, its record as key=value pairs.
  const Outcome t = dem(capped);
  ASSERT_EQ(t.rc, 0) << t.err;
  EXPECT_NE(t.out.find("stages.3 "), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("gravity_mps2=2 "), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("ended_by=time cap"), std::string::npos) << t.out;
  const Outcome c = dem(with(capped, {"--format", "csv"}));
  ASSERT_EQ(c.rc, 0) << c.err;
  EXPECT_NE(c.out.find(",stages.1,stages.2,stages.3,"), std::string::npos) << c.out;
  // A settled bed: every stage by its threshold, below it; no warning at the default cap.
  const Outcome s = dem(with({"prepare", "--gravity", "9.81", "--out", bed, "--format", "json"}, kTinyScene));
  EXPECT_EQ(s.err.find("warning"), std::string::npos) << s.err;
  const auto settled = nlohmann::json::parse(s.out);
  ASSERT_EQ(settled["stages"].size(), 1u);
  EXPECT_EQ(settled["stages"][0]["ended_by"], "threshold");
  EXPECT_LT(settled["stages"][0]["kinetic_energy_over_threshold"].get<double>(), 1.0);
  std::remove(bed.c_str());
}

TEST(DemCommand, APreparationRemovesItsPeriodicCheckpointsOnceTheBedIsWritten) {
  const std::string bed = temp_path("periodic.bed");
  // 1e-5 minutes: one at every decision between two chunks of steps.
  const Outcome o = dem(with({"prepare", "--gravity", "9.81", "--out", bed, "--checkpoint-every", "1e-5", "--format",
                              "json"}, kTinyScene));
  ASSERT_EQ(o.rc, 0) << o.err;
  EXPECT_GT(nlohmann::json::parse(o.out)["checkpoints_written"].get<int>(), 10);
  EXPECT_EQ(slurp(bed), slurp(tiny_bed_path()));   // checkpoints leave the run as it was
  EXPECT_FALSE(std::ifstream(bed + ".checkpoint").good());
  std::remove(bed.c_str());
  // A link given as the checkpoint is written through and stays a link (only a plain file is
  // removed).
  const std::string target = temp_path("periodic.target"), link = temp_path("periodic.link");
  std::ofstream(target) << "x";
  ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0);
  const Outcome l = dem(with({"prepare", "--gravity", "9.81", "--out", bed, "--checkpoint", link, "--checkpoint-every",
                              "1e-5"}, kTinyScene));
  ASSERT_EQ(l.rc, 0) << l.err;
  struct stat st {};
  EXPECT_EQ(::lstat(link.c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_EQ(dem::bed_file_version(slurp(target)), dem::Bed::kPrepareCheckpointVersion);   // the last one
  for (const std::string& f : {bed, target, link}) std::remove(f.c_str());
}

TEST(DemCommand, PrepareResumeRefusesWhatItsCheckpointCarriesAndWhatIsNotOne) {
  const std::string bed = temp_path("refused.bed");
  for (const std::vector<std::string>& flag : std::vector<std::vector<std::string>>{
           {"--gravity", "1"}, {"--seed", "2"}, {"--scene", "paper"}, {"--container-diameter", "0.1"},
           {"--relax-threshold", "1e-5"}, {"--max-stage-time", "9"}}) {
    const Outcome o = dem({"prepare", "--resume", "x.checkpoint", "--out", bed, flag[0], flag[1]});
    EXPECT_EQ(o.rc, kExitBadInput);
    EXPECT_NE(o.err.find(flag[0] + " cannot be given with --resume"), std::string::npos) << o.err;
  }
  Outcome o = dem({"prepare", "--resume", quick_bed_path(), "--out", bed});
  EXPECT_EQ(o.rc, kExitBadInput);
  EXPECT_NE(o.err.find("--resume = " + quick_bed_path() + ": not a preparation checkpoint (bed file v5): a prepared bed"),
            std::string::npos) << o.err;
  o = dem({"prepare", "--resume", relaxed_preparation().checkpoint});
  EXPECT_NE(o.err.find("--out is required"), std::string::npos) << o.err;
  o = dem(with({"prepare", "--gravity", "1", "--out", bed, "--checkpoint-every", "-1"}, kTinyScene));
  EXPECT_EQ(o.rc, kExitBadInput);
  EXPECT_NE(o.err.find("--checkpoint-every = -1 is out of range: [0, 1e4] minutes"), std::string::npos) << o.err;
  o = dem(with({"prepare", "--gravity", "1", "--out", bed, "--engine", "liggghts", "--checkpoint", "x"}, kTinyScene));
  EXPECT_EQ(o.rc, kExitBadInput);
  EXPECT_NE(o.err.find("--checkpoint cannot be given with --engine liggghts"), std::string::npos) << o.err;
  // The checkpoint may not be the bed.
  o = dem(with({"prepare", "--gravity", "1", "--out", bed, "--checkpoint", bed}, kTinyScene));
  EXPECT_EQ(o.rc, kExitBadInput);
  // A bed being prepared is not a bed to run on.
  o = dem({"impact", "--bed", relaxed_preparation().checkpoint, "--velocity", "0.5"});
  EXPECT_EQ(o.rc, kExitBadInput);
  EXPECT_NE(o.err.find("a bed being prepared, not a prepared bed: dem prepare --resume finishes it"), std::string::npos)
      << o.err;
  // A directory given to --resume is named as --resume, not as the --checkpoint it defaults to.
  const std::string dir = temp_path("resume_dir");
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"prepare", "--resume", dir, "--out", bed}, std::vector<std::string>{"impact", "--resume", dir}}) {
    o = dem(args);
    EXPECT_EQ(o.rc, kExitBadInput) << args[0];
    EXPECT_NE(o.err.find("--resume = " + dir + " is a directory"), std::string::npos) << o.err;
  }
  ::rmdir(dir.c_str());
  EXPECT_FALSE(std::ifstream(bed).good());   // nothing written by any of them
}

TEST(DemCommand, ACheckpointGivenAsBedStartsANewImpactOnItsBeadsWithANote) {
  const std::string cp = interrupted_checkpoint("as_bed.checkpoint", 0.6, 1, 5);
  const Outcome o = dem({"impact", "--bed", cp, "--velocity", "0.3", "--time-cap", "0.002", "--format", "json", "--quiet"});
  EXPECT_EQ(o.rc, 0) << o.err;
  EXPECT_NE(o.err.find("is an impact checkpoint: a new impact starts on its beads as they are"), std::string::npos)
      << o.err;
  EXPECT_EQ(nlohmann::json::parse(o.out)["velocity_mps"], 0.3);
  // A checkpoint is the embedded engine's state: LIGGGHTS gives none back, so none is written.
  const Outcome lig = dem({"impact", "--bed", quick_bed_path(), "--velocity", "0.3", "--engine", "liggghts",
                           "--checkpoint", temp_path("never.checkpoint")});
  EXPECT_EQ(lig.rc, kExitBadInput);
  EXPECT_NE(lig.err.find("--checkpoint cannot be given with --engine liggghts"), std::string::npos) << lig.err;
  std::remove(cp.c_str());
}

}  // namespace
}  // namespace regolith::cli
