#include "regolith/cli/calibration_data.h"

#include <cmath>

#include "regolith/cli/errors.h"
#include "regolith/model/parameters.h"

namespace regolith::cli {

std::vector<inversion::DepthPoint> calibration_points(const CsvTable& t, double diameter_m) {
  const int fr = t.column("froude") >= 0 ? t.column("froude") : t.column("fr");
  const int zd = t.column("z_stop_over_d");
  const int v = t.column("velocity"), g = t.column("gravity"), z = t.column("z_stop");
  const bool scaled = fr >= 0 && zd >= 0;
  if (!scaled && !(v >= 0 && g >= 0 && z >= 0))
    throw InputError(t.source + ": needs columns froude (or fr),z_stop_over_d or velocity,gravity,z_stop");
  std::vector<inversion::DepthPoint> pts;
  std::vector<std::string_view> cells;
  std::vector<std::string> scratch;
  for (std::size_t r = 0; r < t.lines.size(); ++r) {
    t.cells(r, cells, scratch);
    const std::string where = t.source + " line " + std::to_string(t.lines[r].number) + ": ";
    inversion::DepthPoint p;
    if (scaled) {
      p.froude = parse_number_cell(t, r, fr, cells[fr]);
      p.depth_over_d = parse_number_cell(t, r, zd, cells[zd]);
      if (auto e = model::check_non_negative_finite("froude", p.froude, "")) throw InputError(where + *e);
      if (auto e = model::check_positive_finite("z_stop_over_d", p.depth_over_d, "")) throw InputError(where + *e);
    } else {
      const double vel = parse_number_cell(t, r, v, cells[v]);
      const double grav = parse_number_cell(t, r, g, cells[g]);
      const double depth = parse_number_cell(t, r, z, cells[z]);
      if (auto e = model::check_non_negative_finite("velocity", vel, "m/s")) throw InputError(where + *e);
      if (auto e = model::check_positive_finite("gravity", grav, "m/s^2")) throw InputError(where + *e);
      if (auto e = model::check_positive_finite("z_stop", depth, "m")) throw InputError(where + *e);
      p.froude = model::froude_number(vel, grav, diameter_m);
      p.depth_over_d = depth / diameter_m;
      // Each value may be finite and positive while the ratios overflow or underflow.
      if (!std::isfinite(p.froude))
        throw InputError(where + "velocity = " + model::message_number(vel) + " m/s at gravity = " +
                         model::message_number(grav) + " m/s^2 gives Fr = v / sqrt(g D) beyond the "
                         "range of a double; velocity / sqrt(gravity D) must be finite");
      if (!(std::isfinite(p.depth_over_d) && p.depth_over_d > 0.0))
        throw InputError(where + "z_stop = " + model::message_number(depth) + " m gives z_stop / D = " +
                         model::message_number(p.depth_over_d) + ": must be > 0 and finite");
    }
    pts.push_back(p);
  }
  return pts;
}

}  // namespace regolith::cli
