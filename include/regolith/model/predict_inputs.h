// What a prediction does to its inputs before the model sees them, in one place for every client
// (the CLI's predict, single and --batch, and the Python module): defaults, the derived effective
// diameter and projectile density, the choice of path (physical, fit, a Table 1 law), and the
// range checks of model/input_ranges.h. The same inputs give the same numbers from either client
// because both call prepare_case and predict_prepared.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "regolith/model/prediction.h"
#include "regolith/util/errors.h"

namespace regolith::model {

// One case, fields named like the CLI's flags (SI units; the friction angle in degrees).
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
  PredictOptions options;
  // alpha, eta, z1' of the physical path from a constants file (--constants FILE).
  std::optional<ScalingConstants> constants;
  std::string constants_file;
};

// How fields are named in messages: "--friction-angle" on the command line,
// "cases.csv line 7: friction_angle" in a batch, "friction_angle" in Python (a keyword).
struct FieldNamer {
  const std::string* source = nullptr;   // batch file, or none
  int line = 0;                          // its line
  bool flag_style = true;                // --friction-angle or friction_angle
  std::string prefix() const;            // "" or "cases.csv line 7: ", built only for a message
  std::string operator()(const std::string& dashed) const;
};

// Inputs of a case that were not given but derived, shown in every output format.
struct DerivedInputs {
  double diameter_m = 0.0;              // D, or the effective D' = 2 sqrt(A / pi)
  bool diameter_derived = false;        // from area
  double projectile_density_kgpm3 = 0.0;
  bool density_derived = false;         // m / (pi D^3 / 6), a sphere's
};

// One validated case, ready for the model layer.
struct PreparedCase {
  double froude = 0.0;
  DerivedInputs derived;
  std::vector<std::string> warnings;    // about the inputs (unused by the law, derived density)
  LawContext context;
  std::optional<Eq12Drag> eq12;         // law sunday2022
  std::unique_ptr<DragLaw> law;         // a Table 1 law
  std::string path;                     // "physical", "fit" or "law_params"
};

// Validates one case against the model's input ranges (model/input_ranges.h). Throws
// util::InputError with one line naming the field, its value and the accepted range.
PreparedCase prepare_case(const PredictInput& in, const PredictSetup& setup,
                          const FieldNamer& name);
Prediction predict_prepared(const PreparedCase& c, const PredictSetup& setup);
Trajectory trajectory_prepared(const PreparedCase& c, const PredictSetup& setup, int samples);

// z_stop [m] alone: for law sunday2022 by the closed form of the depth only (method auto or
// closed), at a fraction of predict_prepared's cost; otherwise predict_prepared's z_stop. The
// same double as predict_prepared(c, setup).z_stop_m.
double depth_prepared(const PreparedCase& c, const PredictSetup& setup);

// The depth alone of many fit-path cases of law sunday2022 at once: columns of n values in SI units
// (velocity or froude null, not both), the fit path's inputs and nothing else. Fills z_stop_m [m]
// and, where not null, froude_out with the same doubles as prepare_case and depth_prepared give
// case by case (method auto or closed), the depth by depth_scaled_lanes' columns, and, where not
// null, beyond with 1 for the cases that have calibration_warnings (0 else). Returns false at the
// first chunk with an input out of its range, having filled nothing reliable: the caller then
// goes case by case for the message.
struct FitColumns {
  const double* mass = nullptr;
  const double* diameter = nullptr;
  const double* gravity = nullptr;
  const double* velocity = nullptr;
  const double* froude = nullptr;
  const double* f0_prime = nullptr;
  const double* h_prime = nullptr;
  const double* z1_ratio = nullptr;
};
bool depth_fit_columns(const FitColumns& in, std::size_t n, double* z_stop_m, double* froude_out,
                       unsigned char* beyond = nullptr);

// prepare_case, then predict_prepared.
Prediction predict_case(const PredictInput& in, const PredictSetup& setup, const FieldNamer& name);

}  // namespace regolith::model
