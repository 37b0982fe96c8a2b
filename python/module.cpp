// The `regolith` Python module: the layers' capabilities on NumPy arrays (docs/python.md).
#include <pybind11/pybind11.h>

#include "module.h"

PYBIND11_MODULE(regolith, m) {
  m.doc() =
      "Slow impacts into granular regolith (Sunday et al. 2022): predictions on NumPy arrays, "
      "inversions, accelerometer traces and the mission cases. SI units everywhere (angles in degrees), the same numbers as the "
      "`regolith` command line.";
  m.attr("__version__") = REGOLITH_VERSION;
  regolith::python::add_predict(m);
  regolith::python::add_cases(m);
  regolith::python::add_invert(m);
  regolith::python::add_telemetry(m);
}
