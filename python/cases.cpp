// regolith.cases: mission-case files and the mission table, through the cases layer.
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "module.h"
#include "regolith/cases/case_file.h"
#include "regolith/cases/case_table.h"

namespace py = pybind11;

namespace regolith::python {
namespace {

py::dict sourced(const cases::Sourced& s) {
  py::dict d;
  d["value"] = s.value;
  d["source"] = s.source;
  d["assumption"] = s.assumption;
  d["note"] = s.note;
  return d;
}

py::object optional_sourced(const std::optional<cases::Sourced>& s) {
  return s ? py::object(sourced(*s)) : py::object(py::none());
}

py::dict material(const cases::MaterialCase& m) {
  py::dict d;
  d["name"] = m.name;
  d["file"] = m.file;
  d["bulk_density"] = sourced(m.bulk_density_kgpm3);
  py::dict phi;
  phi["min"] = m.friction_angle_deg.min;
  phi["max"] = m.friction_angle_deg.max;
  phi["source"] = m.friction_angle_deg.source;
  phi["assumption"] = m.friction_angle_deg.assumption;
  phi["note"] = m.friction_angle_deg.note;
  d["friction_angle"] = phi;
  return d;
}

py::dict mission_case(const cases::MissionCase& c) {
  py::dict d;
  d["file"] = c.file;
  d["mission"] = c.mission;
  d["event"] = c.event;
  d["target"] = c.target;
  d["note"] = c.note;
  py::dict p;
  p["shape"] = c.projectile.shape;
  p["mass"] = sourced(c.projectile.mass_kg);
  p["area"] = optional_sourced(c.projectile.area_m2);
  p["effective_diameter"] = optional_sourced(c.projectile.effective_diameter_m);
  p["density"] = optional_sourced(c.projectile.density_kgpm3);
  p["volume"] = optional_sourced(c.projectile.volume_m3);
  // What the file implies, as the table uses it.
  p["d_eff"] = c.projectile.effective_diameter();
  p["rho_p"] = c.projectile.density();
  d["projectile"] = p;
  d["impact_speed"] = sourced(c.impact_speed_mps);
  d["gravity"] = sourced(c.gravity_mps2);
  d["material"] = material(c.material);
  return d;
}

// The keys of `regolith cases --format json`; unbounded depths and durations are inf.
py::dict table_row(const cases::CaseRow& r) {
  py::dict d;
  d["mission"] = r.mission;
  d["event"] = r.event;
  d["target"] = r.target;
  d["material"] = r.material;
  d["v_c"] = r.v_c_mps;
  d["gravity"] = r.gravity_mps2;
  d["d_eff"] = r.d_eff_m;
  d["mass"] = r.mass_kg;
  d["projectile_density"] = r.projectile_density_kgpm3;
  d["bulk_density"] = r.bulk_density_kgpm3;
  d["friction_angle_lo"] = r.phi_lo_deg;
  d["friction_angle_hi"] = r.phi_hi_deg;
  d["froude"] = r.froude;
  d["regime"] = r.regime;
  // An event outside the model (a rebound) has no band: None, with the reason in outside_model.
  const bool band = r.outside_model.empty();
  auto banded = [&](double v) { return band ? py::object(py::float_(v)) : py::object(py::none()); };
  d["z_stop_lo"] = banded(r.z_stop_lo_m);
  d["z_stop_hi"] = banded(r.z_stop_hi_m);
  d["t_stop_lo"] = banded(r.t_stop_lo_s);
  d["t_stop_hi"] = banded(r.t_stop_hi_s);
  d["validity"] = r.validity;
  d["method"] = r.method;
  d["assumptions"] = r.has_assumption;
  d["outside_model"] = r.outside_model;
  d["file"] = r.file;
  return d;
}

// A case file's problems are bad input: ValueError with the reader's one-line message.
template <class F>
auto as_value_error(F&& f) {
  try {
    return f();
  } catch (const cases::CaseFileError& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace

void add_cases(py::module_& m) {
  py::module_ c = m.def_submodule(
      "cases", "Mission-case files (mission_cases/*.toml) and the mission table (docs/mission-cases.md).");
  // `import regolith.cases` finds the submodule too.
  py::module_::import("sys").attr("modules")["regolith.cases"] = c;
  c.def(
      "load",
      [](const std::string& path) { return as_value_error([&] { return mission_case(cases::read_case_file(path)); }); },
      py::arg("path"),
      "Reads one mission-case file into a dict: mission, event, target, note, projectile (mass [kg],\n"
      "area [m^2], effective_diameter [m], density [kg/m^3], volume [m^3], each a dict of value,\n"
      "source, assumption, note, or None; d_eff [m] and rho_p [kg/m^3] as implied), impact_speed\n"
      "[m/s], gravity [m/s^2] and material (bulk_density [kg/m^3], friction_angle min/max [deg]).\n"
      "A bad file raises ValueError naming the file, line and field.");
  c.def(
      "table",
      [](const std::vector<std::string>& paths, int angle_samples) {
        return as_value_error([&] {
          cases::TableOptions opt;
          opt.angle_samples = angle_samples;
          py::list rows;
          for (const auto& f : cases::case_files(paths))
            rows.append(table_row(cases::evaluate_case(cases::read_case_file(f), opt)));
          return rows;
        });
      },
      py::arg("paths"), py::arg("angle_samples") = 33,
      "The mission table (`regolith cases PATHS --format json`) as a list of dicts, one a case, with\n"
      "the CLI's keys: v_c [m/s], gravity [m/s^2], d_eff [m], mass [kg], projectile_density and\n"
      "bulk_density [kg/m^3], friction_angle_lo/hi [deg], froude, regime, the depth band z_stop_lo/hi\n"
      "[m] and duration band t_stop_lo/hi [s] over the friction-angle range (inf where some angle\n"
      "gives no arrest; None for an event outside the model), validity, method, assumptions,\n"
      "outside_model (why the model does not describe the event, or ''), file. `paths`: files or folders (a folder\n"
      "gives its *.toml files, sorted).");
}

}  // namespace regolith::python
