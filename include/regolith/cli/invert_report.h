// How `regolith invert` (and every command that ends in an inversion) reports a posterior:
// table/markdown/json/csv, the --posterior density file, the --plot figure and the columns a
// --batch row gains. A report carries the posterior with its flags, the derived inputs the model
// used (projectile density, effective diameter, Froude number, regime) and the caveats, so that
// every format shows the same things.
#pragma once

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "regolith/cli/output.h"
#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/site_grid.h"

namespace regolith::util {
class OutputTransaction;
}

namespace regolith::cli {

// What the model used for one impact that the user did not give directly.
struct ImpactInputs {
  std::string label;                     // "the impact", "line 3"
  double diameter_m = 0.0;               // the diameter the model used
  bool diameter_from_area = false;       // D' = 2 sqrt(A / pi), from --area alone
  double projectile_density_kgpm3 = 0.0;
  bool density_from_sphere = false;      // m / (pi D^3 / 6): not given
  double froude = 0.0;                   // v / sqrt(g D) at the nominal inputs
  std::string regime;                    // "I", "II" or "no_arrest" at the posterior median
};

struct InvertReport {
  inversion::SitePosterior post;
  std::vector<ImpactInputs> inputs;      // one per impact; empty: not shown (bare posterior)
  // The caveats are post.caveats: its flags and messages, and the report's warnings there.
};

// The report of a site's posterior: derived inputs at the posterior median and nominal inputs,
// the model's calibration warnings (Fr > 10, which inversion::solve also flags
// `beyond_tested_froude`), and a
// warning when an area is given but the projectile density is a sphere's.
// `diameter_from_area[i]` says impact i's diameter is D' from its area.
InvertReport make_report(const inversion::SiteProblem& site,
                         const std::vector<bool>& diameter_from_area, inversion::SitePosterior post);

// The JSON object of a report (invert's result keys; docs/inversion.md).
nlohmann::ordered_json report_json(const InvertReport& r);

void print_report(const InvertReport& r, Format fmt, std::ostream& out);
// A bare posterior (no derived inputs, no caveats), as before reports existed.
void print_posterior(const inversion::SitePosterior& post, Format fmt, std::ostream& out);

// "# regolith posterior v1" CSV: 1-D `x,density,cdf`; 2-D `friction_angle,bulk_density,density`
// on the tensor grid.
std::string posterior_csv(const inversion::SitePosterior& post);

// Density with its 68 % and 95 % bands (1-D), or density map with its 68 % and 95 % credible
// contours and both marginals (2-D), as PNG; flags and warnings printed on the figure, prior
// bounds drawn when the posterior is at one.
// The figure is drawn into `outputs`' staging file for `path` (declared there as `field`).
void plot_report(util::OutputTransaction& outputs, const InvertReport& r, const std::string& path,
                 const std::string& field);
// The gnuplot script plot_report renders, with its data blocks (name without '$', rows).
struct FigureScript {
  int width_px = 800, height_px = 500;
  std::vector<std::pair<std::string, std::string>> blocks;
  std::string script;
};
FigureScript figure_script(const InvertReport& r);

// The columns a --batch output row gains, and their values for one report: the results, then
// the derived inputs (`;`-joined over a site's impacts) and the warnings.
std::vector<std::string> batch_result_columns(inversion::FreeSet f);
void append_batch_result(std::string& row, const InvertReport& r);

// The cells of a --batch table row: each parameter's median and intervals, Fr, regime,
// projectile density, flags, warnings; and their header.
std::vector<std::string> batch_table_header(inversion::FreeSet f);
std::vector<std::string> batch_table_cells(const InvertReport& r);

}  // namespace regolith::cli
