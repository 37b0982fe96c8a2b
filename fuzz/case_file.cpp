// `regolith cases FILE.toml`: a mission-case file (a `[material] file` is looked up beside
// fuzz/case.toml, which does not exist: the lookup's errors are exercised, not a second file).
#include "fuzz_common.h"
#include "regolith/cases/case_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regolith;
  try {
    const cases::MissionCase c =
        cases::parse_case_text(fuzz::text_of(data, size), "/nonexistent-regolith-fuzz/case.toml");
    const auto& p = c.projectile;
    for (double v : {p.mass_kg.value, c.impact_speed_mps.value, c.gravity_mps2.value,
                     c.material.bulk_density_kgpm3.value, c.material.friction_angle_deg.min,
                     c.material.friction_angle_deg.max, p.effective_diameter(), p.area(), p.density()})
      fuzz::require_finite(v, "a case value");
    if (!(p.effective_diameter() > 0.0 && p.area() > 0.0 && p.density() > 0.0))
      fuzz::finding("a derived projectile size or density that is not positive");
  } catch (const cases::CaseFileError&) {
  }
  return 0;
}
