// `regolith predict`: one impact from flags, or one impact a row with --batch.
#pragma once

#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "regolith/model/prediction.h"

namespace regolith::cli {

// One case, fields named like the flags (SI units; the friction angle in degrees).
struct PredictInput {
  std::optional<double> mass, diameter, gravity, velocity, froude;
  std::optional<double> friction_angle, bulk_density, alpha, eta, z1_ratio;
  std::optional<double> f0_prime, h_prime;
  std::optional<double> projectile_density, area;
};

// What is common to every case of a run.
struct PredictSetup {
  std::string law = "sunday2022";
  std::map<std::string, double> law_params;
  model::PredictOptions options;
  // alpha, eta, z1' of the physical path from a constants file (--constants FILE).
  std::optional<model::ScalingConstants> constants;
  std::string constants_file;
};

// How fields are named in messages: "--friction-angle" on the command line,
// "cases.csv line 7: friction_angle" in a batch.
struct FieldNamer {
  const std::string* source = nullptr;   // batch file, or none on the command line
  int line = 0;                          // its line
  bool flag_style = true;                // --friction-angle or friction_angle
  std::string prefix() const;            // "" or "cases.csv line 7: ", built only for a message
  std::string operator()(const std::string& dashed) const;
};

// Inputs of a case that were not given but derived, shown in every output format.
struct DerivedInputs {
  double diameter_m = 0.0;              // D, or the effective D' = 2 sqrt(A / pi)
  bool diameter_derived = false;        // from --area
  double projectile_density_kgpm3 = 0.0;
  bool density_derived = false;         // m / (pi D^3 / 6), a sphere's
};

// One validated case, ready for the model layer.
struct PreparedCase {
  double froude = 0.0;
  DerivedInputs derived;
  std::vector<std::string> warnings;    // about the inputs (unused by the law, derived density)
  model::LawContext context;
  std::optional<model::Eq12Drag> eq12;      // law sunday2022
  std::unique_ptr<model::DragLaw> law;      // a Table 1 law
  std::string path;                         // "physical", "fit" or "law_params"
};

// Validates one case against the model's input ranges (model/input_ranges.h). Throws InputError
// with one line naming the field, its value and the accepted range.
PreparedCase prepare_case(const PredictInput& in, const PredictSetup& setup,
                          const FieldNamer& name);
model::Prediction predict_prepared(const PreparedCase& c, const PredictSetup& setup);
model::Trajectory trajectory_prepared(const PreparedCase& c, const PredictSetup& setup, int samples);

// prepare_case, then predict_prepared.
model::Prediction predict_case(const PredictInput& in, const PredictSetup& setup,
                               const FieldNamer& name);

// The whole command; returns the exit status (0, 1 or 2).
int predict_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// Built-in default: the paper's 1 kg, 10 cm sphere on glass beads at Earth and Phobos gravity.
int demo_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace regolith::cli
