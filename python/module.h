// The parts of the Python module, each adding its functions.
#pragma once

#include <pybind11/pybind11.h>

#include "regolith/inversion/ensemble_sampler.h"
#include "regolith/inversion/site_grid.h"

namespace regolith::python {

void add_predict(pybind11::module_& m);
void add_cases(pybind11::module_& m);   // the submodule regolith.cases
void add_invert(pybind11::module_& m);
void add_telemetry(pybind11::module_& m);   // the submodule regolith.telemetry

// A posterior as regolith.invert returns it: keyed as `regolith invert --format json` (each
// parameter's keys prefixed with its name when both are free), the density curve as arrays, and
// with `chain` the sampler's samples.
pybind11::dict invert_result(const inversion::SitePosterior& post,
                             const inversion::McmcPosterior* chain = nullptr);

}  // namespace regolith::python
