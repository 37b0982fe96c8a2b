// The CLI's error channels: bad user input (exit 2, one line naming the field, its value and the
// accepted range) and internal failure (exit 1).
#pragma once

#include <stdexcept>
#include <string>

namespace regolith::cli {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

}  // namespace regolith::cli
