// The parts of the Python module, each adding its functions.
#pragma once

#include <pybind11/pybind11.h>

namespace regolith::python {

void add_predict(pybind11::module_& m);
void add_cases(pybind11::module_& m);   // the submodule regolith.cases
void add_invert(pybind11::module_& m);
void add_telemetry(pybind11::module_& m);   // the submodule regolith.telemetry

}  // namespace regolith::python
