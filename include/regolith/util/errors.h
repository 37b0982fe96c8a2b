// The one error type every layer throws for a user's bad input (a file that is a folder, an
// output over an input): the CLI prints its message on one line and exits 2. It lives below all
// layers so that file handling, which every layer does, names problems the same way.
#pragma once

#include <stdexcept>

namespace regolith::util {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace regolith::util
