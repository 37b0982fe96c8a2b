// `regolith invert --batch OBS.csv`: the observation table.
#include <algorithm>

#include "batch_table.h"
#include "regolith/inversion/inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    for (const auto& k : regolith::inversion::invert_input_keys()) {
      std::string name = k.key;
      // Prior ranges (LO:HI) and solve-for are text, not numbers.
      if (name == "solve-for" || name.find("-range") != std::string::npos) continue;
      std::replace(name.begin(), name.end(), '-', '_');
      c.push_back(name);
    }
    return c;
  }();
  regolith::fuzz::drive_batch_table(data, size, columns);
  return 0;
}
