// `regolith predict`: one impact from flags, or one impact a row with --batch.
#pragma once

#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "regolith/model/predict_inputs.h"

namespace regolith::cli {

// The inputs and their validation live in the model layer (model/predict_inputs.h), shared
// with the Python module; the command uses them under its own names.
using model::DerivedInputs;
using model::FieldNamer;
using model::PredictInput;
using model::PredictSetup;
using model::PreparedCase;
using model::predict_case;
using model::predict_prepared;
using model::prepare_case;
using model::trajectory_prepared;

// The whole command; returns the exit status (0, 1 or 2).
int predict_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// Built-in default: the paper's 1 kg, 10 cm sphere on glass beads at Earth and Phobos gravity.
int demo_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace regolith::cli
