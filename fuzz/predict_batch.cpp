// `regolith predict --batch CASES.csv`: the case table.
#include "batch_table.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The columns of predict's case fields (docs/cli.md), as its batch reader names them.
  static const std::vector<std::string> columns{
      "mass",         "diameter", "gravity",  "velocity", "froude",  "friction_angle",
      "bulk_density", "alpha",    "eta",      "z1_ratio", "f0_prime", "h_prime",
      "projectile_density", "area"};
  regolith::fuzz::drive_batch_table(data, size, columns);
  return 0;
}
