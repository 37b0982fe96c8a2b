// Runs a command function as main() would, capturing its exit status and both streams.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace regolith::cli::test {

struct Outcome {
  int rc;
  std::string out, err;
};

template <class Command>
Outcome run_command(Command&& command, const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int rc = command(args, out, err);
  return {rc, out.str(), err.str()};
}

}  // namespace regolith::cli::test
