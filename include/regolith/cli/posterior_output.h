// How a posterior is written (table, markdown, json, csv), shared by `regolith invert` and
// `regolith telemetry --invert`, so that both print the same keys in the same way.
#pragma once

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "regolith/cli/output.h"
#include "regolith/inversion/grid_posterior.h"

namespace regolith::cli {

// The JSON object of docs/inversion.md (solve_for, unit, median, map, ci68, ci95, method, ...).
nlohmann::ordered_json posterior_json(const inversion::Problem& p, const inversion::Posterior& post);

// The CSV columns and their cells, in order.
std::vector<std::pair<std::string, std::string>> posterior_csv_cells(const inversion::Posterior& post);

// The whole output of one posterior in `fmt` (json: the object above; csv: header and one row).
void write_posterior(const inversion::Problem& p, const inversion::Posterior& post, Format fmt,
                     std::ostream& out);

}  // namespace regolith::cli
