// The data table of `regolith calibrate`: one impact a row, as (Fr, z_stop / D) points. Apart
// from the command so that its parsing can be exercised (tests, fuzzing) without the fits.
#pragma once

#include <vector>

#include "regolith/cli/csv.h"
#include "regolith/inversion/calibration_fit.h"

namespace regolith::cli {

// Columns froude (or fr, what `regolith dem sweep` writes) and z_stop_over_d, or velocity [m/s],
// gravity [m/s^2] and z_stop [m] with D = diameter_m; other columns are ignored. Throws
// InputError naming the table, the line and the column of a bad cell, or the columns missing.
std::vector<inversion::DepthPoint> calibration_points(const CsvTable& t, double diameter_m);

}  // namespace regolith::cli
