// `regolith predict --constants FILE.toml`: a constants file.
#include "fuzz_common.h"
#include "regolith/cases/constants_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regolith;
  try {
    const cases::ConstantsFile c = cases::parse_constants_text(fuzz::text_of(data, size), "fuzz.toml");
    const auto& s = c.scaling;
    for (double v : {s.value.alpha, s.value.eta, s.value.z1_ratio}) {
      fuzz::require_finite(v, "scaling");
      if (!(v > 0.0)) fuzz::finding("a scaling constant that is not positive");
    }
    for (const auto& row : s.covariance)
      for (double v : row) fuzz::require_finite(v, "scaling.covariance");
    if (c.fit) {
      for (double v : {c.fit->value.f0_prime_kg, c.fit->value.h_prime_kg, c.fit->value.z1_ratio})
        fuzz::require_finite(v, "fit");
      for (const auto& row : c.fit->covariance)
        for (double v : row) fuzz::require_finite(v, "fit.covariance");
    }
    if (c.summary) {
      fuzz::require_finite(c.summary->fr_min, "summary.fr_min");
      fuzz::require_finite(c.summary->residual_sigma, "summary.residual_sigma");
    }
  } catch (const cases::CaseFileError&) {
  }
  return 0;
}
