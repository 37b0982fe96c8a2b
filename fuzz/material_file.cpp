// `regolith sensitivity --material FILE.toml`: a material file.
#include "fuzz_common.h"
#include "regolith/cases/case_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regolith;
  try {
    const cases::MaterialCase m = cases::parse_material_text(fuzz::text_of(data, size), "fuzz.toml");
    fuzz::require_finite(m.bulk_density_kgpm3.value, "bulk_density");
    fuzz::require_finite(m.friction_angle_deg.min, "friction_angle.min");
    fuzz::require_finite(m.friction_angle_deg.max, "friction_angle.max");
    if (!(m.friction_angle_deg.min > 0.0 && m.friction_angle_deg.max < 90.0 &&
          m.friction_angle_deg.min <= m.friction_angle_deg.max && m.bulk_density_kgpm3.value > 0.0))
      fuzz::finding("a material value out of its range");
  } catch (const cases::CaseFileError&) {
  }
  return 0;
}
