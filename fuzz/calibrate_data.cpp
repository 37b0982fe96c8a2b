// `regolith calibrate DATA.csv`: the (Fr, z_stop / D) points.
#include "fuzz_common.h"
#include "regolith/cli/calibration_data.h"
#include "regolith/cli/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regolith;
  try {
    const cli::CsvTable t = cli::parse_csv(fuzz::text_of(data, size), "fuzz.csv");
    for (const auto& p : cli::calibration_points(t, 0.1)) {
      fuzz::require_finite(p.froude, "froude");
      fuzz::require_finite(p.depth_over_d, "depth_over_d");
      if (!(p.froude >= 0.0 && p.depth_over_d > 0.0)) fuzz::finding("a point out of its range");
    }
  } catch (const cli::InputError&) {
  }
  return 0;
}
