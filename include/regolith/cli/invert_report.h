// How `regolith invert` (and every command that ends in an inversion) reports a posterior:
// table/markdown/json/csv, the --posterior density file, the --plot figure and the columns a
// --batch row gains.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "regolith/cli/output.h"
#include "regolith/inversion/grid_posterior.h"
#include "regolith/inversion/site_grid.h"

namespace regolith::cli {

// One parameter's quantiles from a method's Posterior summary.
inversion::ParameterSummary parameter_summary(const inversion::Posterior& p,
                                              const inversion::Prior& prior);

// The single-impact grid's result in the common form (its density curve on 401 points).
inversion::SitePosterior from_single_impact(const inversion::Problem& p,
                                            const inversion::Posterior& post);

void print_posterior(const inversion::SitePosterior& post, Format fmt, std::ostream& out);

// "# regolith posterior v1" CSV: 1-D `x,density,cdf`; 2-D `friction_angle,bulk_density,density`
// on the tensor grid.
std::string posterior_csv(const inversion::SitePosterior& post);

// Density with its 68 % and 95 % bands (1-D), or density map with its 68 % and 95 % credible
// contours and both marginals (2-D), as PNG.
void plot_posterior(const inversion::SitePosterior& post, const std::string& path,
                    const std::string& field);

// The columns a --batch output row gains, and their values for one posterior.
std::vector<std::string> batch_result_columns(inversion::FreeSet f);
void append_batch_result(std::string& row, const inversion::SitePosterior& post);

}  // namespace regolith::cli
