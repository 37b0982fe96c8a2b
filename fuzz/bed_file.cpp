// `regolith dem impact --bed FILE` and `--resume CHECKPOINT`: a bed file. Most mutations would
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
  try {
    const dem::Bed b = dem::parse_bed(with_matching_checksum(fuzz::text_of(data, size)));
    const dem::Beads& q = b.beads;
    for (const auto* v : {&q.x, &q.y, &q.z, &q.r, &q.vx, &q.vy, &q.vz, &q.wx, &q.wy, &q.wz})
      fuzz::require_finite(*v, "a bead column");
    for (double r : q.r)
      if (!(r > 0.0)) fuzz::finding("a bead radius that is not positive");
    if (b.projectile) {
      fuzz::require_finite(b.projectile->pos.z, "the projectile");
      fuzz::require_finite(b.projectile->vel.z, "the projectile");
    }
    if (b.contacts && b.contacts->force.size() != q.size()) fuzz::finding("forces not one a bead");
    if (b.impact)
      for (const auto& row : b.impact->trace) fuzz::require_finite(row.a, "the trace");
    // The checkpoint state is what a resume hands the engine.
    if (b.contacts && b.impact && b.projectile) dem::checkpoint_state(b);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
