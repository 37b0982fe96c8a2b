// `regolith dem impact --bed FILE`, `--resume CHECKPOINT` and `dem prepare --resume`: a bed file. Most mutations would
// only meet the checksum: when the text has a checksum line, it is made to match the rest (as a
// deliberate edit would leave it), so that the rows behind it are reached.
#include <cinttypes>
#include <stdexcept>

#include "fuzz_common.h"
#include "regolith/dem/bed.h"

namespace {

std::string with_matching_checksum(std::string text) {
  const std::string magic = "# regolith dem bed v", tag = "# checksum = fnv1a64:";
  const std::size_t l1 = text.find('\n');
  if (text.rfind(magic, 0) != 0 || l1 == std::string::npos) return text;
  const std::size_t l2 = text.find('\n', l1 + 1);
  if (l2 == std::string::npos || text.compare(l1 + 1, tag.size(), tag) != 0) return text;
  const int version = std::atoi(text.c_str() + magic.size());
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64,
                regolith::dem::bed_checksum(std::string_view(text).substr(l2 + 1), version));
  return text.substr(0, l1 + 1) + tag + hex + text.substr(l2);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regolith;
  const std::string text = with_matching_checksum(fuzz::text_of(data, size));
  if (dem::bed_file_version(text) < 0) fuzz::finding("a negative bed file version");
  auto check_beads = [](const dem::Beads& q) {
    for (const auto* v : {&q.x, &q.y, &q.z, &q.r, &q.vx, &q.vy, &q.vz, &q.wx, &q.wy, &q.wz})
      fuzz::require_finite(*v, "a bead column");
    for (double r : q.r)
      if (!(r > 0.0)) fuzz::finding("a bead radius that is not positive");
  };
  try {
    check_beads(dem::parse_bed(text).beads);
  } catch (const std::runtime_error&) {
  }
  try {
    const dem::ImpactCheckpoint c = dem::parse_checkpoint(text);
    check_beads(c.bed.beads);
    fuzz::require_finite(c.projectile.pos.z, "the projectile");
    fuzz::require_finite(c.projectile.vel.z, "the projectile");
    if (c.contacts.force.size() != c.bed.beads.size()) fuzz::finding("forces not one a bead");
    for (const auto& row : c.impact.trace) fuzz::require_finite(row.a, "the trace");
    // The checkpoint state is what a resume hands the engine.
    dem::checkpoint_state(c);
  } catch (const std::runtime_error&) {
  }
  try {
    const dem::PrepareCheckpoint c = dem::parse_prepare_checkpoint(text);
    check_beads(c.bed.beads);
    if (c.contacts.force.size() != c.bed.beads.size()) fuzz::finding("forces not one a bead");
    // What the reader accepts, resume_preparation's checks of the settings accept too.
    if (!(c.prepare.stage_factor > 1.0 && c.prepare.stage_min_s > 0.0 && c.prepare.max_settle_time_s > 0.0 &&
          c.prepare.stage_start_s <= c.time_s && c.prepare.segments >= 1))
      fuzz::finding("a preparation checkpoint's settings out of range");
    fuzz::require_finite(c.prepare.wall_s, "the preparation's wall time");
    // The stages a resume recomputes from them (bounded, however many the settings ask for).
    if (dem::preparation_stages(c.prepare.settle_gravity_mps2, c.bed.gravity_mps2, c.prepare.stage_factor).empty())
      fuzz::finding("no preparation stage");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
