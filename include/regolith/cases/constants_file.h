// Constants files (docs/calibration.md): the Eq. 12 scaling constants alpha, eta, z1' with their
// 3x3 covariance, and the Froude-form fit (f'_o, h', z'_1) they were derived from, with its own
// covariance and the friction angle, bulk density and projectile of the derivation. Written by
// `regolith calibrate --out FILE`; read by `predict --constants FILE` (and the inversion). TOML,
// with a `schema` version key; read with the same one-line file/line/field errors as case files.
#pragma once

#include <optional>
#include <string>

#include "regolith/cases/case_file.h"
#include "regolith/model/parameters.h"

namespace regolith::cases {

inline constexpr const char* kConstantsSchema = "regolith-constants-1";

// The Froude-form fit of paper Sect. 3.1, covariance in the order (f0_prime_kg, h_prime_kg,
// z1_ratio).
struct FitConstantsWithCovariance {
  model::FitConstants value;
  double covariance[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
};

// What alpha and eta were derived at (paper Eqs. 10-11 solved for them): the friction angle and
// bulk density of the calibration material and the calibration projectile.
struct DerivedAt {
  double friction_angle_deg = 0.0;
  double bulk_density_kgpm3 = 0.0;
  double projectile_mass_kg = 0.0;
  double projectile_diameter_m = 0.0;
  double projectile_density_kgpm3 = 0.0;
};

// Statistics of the fit, for the reader's information.
struct FitSummary {
  int points = 0;
  double fr_min = 0.0, fr_max = 0.0;
  double residual_sigma = 0.0;     // [D] standard deviation of the z_stop / D residuals
};

struct ConstantsFile {
  model::ScalingConstantsWithCovariance scaling;   // alpha, eta, z1_ratio (always present)
  std::optional<FitConstantsWithCovariance> fit;   // present when written by a fit
  std::optional<DerivedAt> derived_at;             // required with `fit`
  std::optional<FitSummary> summary;
  std::string method;                              // how the numbers were made
};

// Reads and validates a constants file: values positive and finite, covariances symmetric with
// non-negative diagonals and correlations in [-1, 1]. scaling.source is set to the file path
// (or the file's `source` when it has one). Throws CaseFileError with file, line and field.
// A folder, a missing or unreadable file, and a file larger or more deeply nested than the schema
// allows many times over (64 KiB, 4 KiB a line, arrays of at most 16 values) are CaseFileErrors
// too; a number whose literal lies beyond the range of a double is named, not clamped.
ConstantsFile read_constants_file(const std::string& path);
// The same from a file's text; `source` names it in messages.
ConstantsFile parse_constants_text(const std::string& text, const std::string& source);

// The file's text (numbers in their shortest round-trip form).
std::string format_constants_file(const ConstantsFile& c);

// Writes the file through the output transaction (util/output_transaction.h): whole or not at
// all. Throws CaseFileError when it cannot be written.
void write_constants_file(const std::string& path, const ConstantsFile& c);

}  // namespace regolith::cases
