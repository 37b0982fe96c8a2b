// The CLI's error channels: bad user input (exit 2, one line naming the field, its value and the
// accepted range) and internal failure (exit 1).
#pragma once

#include <stdexcept>
#include <string>

#include "regolith/util/errors.h"

namespace regolith::cli {

// The same type as every layer's file handling throws, so a command's `catch (InputError&)`
// also catches "FILE is a directory" from a reader below it.
using InputError = util::InputError;

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

}  // namespace regolith::cli
