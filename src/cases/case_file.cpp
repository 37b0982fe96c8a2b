#include "regolith/cases/case_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "regolith/model/parameters.h"

#include "toml_fields.h"

namespace regolith::cases {

namespace fs = std::filesystem;
using detail::TableReader;
using Range = TableReader::Range;

namespace {
constexpr double kPi = 3.14159265358979323846;

MaterialCase read_material_fields(TableReader& t, const std::string& file, int version) {
  MaterialCase m;
  m.file = file;
  m.name = t.required_string("name");
  if (version >= 2) {
    m.bulk_density_kgpm3 = t.quantity_with_spread("bulk_density", "kg/m^3", Range::positive);
  } else {
    if (t.has("bulk_density") && t.get("bulk_density").is_table())
      for (const char* k : {"sigma", "min", "max"})
        if (t.get("bulk_density").contains(k))
          t.fail("bulk_density", std::string(k) + " needs schema version 2 (schema = '" +
                                     kMaterialSchema + "' or '" + kCaseSchema + "')");
    m.bulk_density_kgpm3 = t.quantity("bulk_density", "kg/m^3", Range::positive);
  }
  m.friction_angle_deg = t.range_quantity("friction_angle", "deg", Range::angle);
  return m;
}

ProjectileCase read_projectile(TableReader& t) {
  t.reject_unknown({"shape", "mass", "area", "effective_diameter", "density", "volume"});
  ProjectileCase p;
  p.shape = t.required_string("shape");
  if (p.shape != "sphere" && p.shape != "box" && p.shape != "cylinder" && p.shape != "other")
    t.fail("shape", "shape = '" + p.shape + "' is not accepted; use sphere, box, cylinder or other");
  p.mass_kg = t.quantity("mass", "kg", Range::positive);
  p.area_m2 = t.optional_quantity("area", "m^2", Range::positive);
  p.effective_diameter_m = t.optional_quantity("effective_diameter", "m", Range::positive);
  if (p.area_m2 && p.effective_diameter_m)
    t.fail("effective_diameter", "give area or effective_diameter, not both (D' = 2 sqrt(A/pi))");
  if (!p.area_m2 && !p.effective_diameter_m)
    t.fail("area", "is required (m^2), or effective_diameter (m)");
  p.density_kgpm3 = t.optional_quantity("density", "kg/m^3", Range::positive);
  p.volume_m3 = t.optional_quantity("volume", "m^3", Range::positive);
  if (p.density_kgpm3 && p.volume_m3) t.fail("volume", "give density or volume, not both");
  if (!p.density_kgpm3 && !p.volume_m3 && p.shape != "sphere")
    t.fail("volume", "is required (m^3), or density (kg/m^3), for shape = '" + p.shape + "'");
  // Each value finite, what follows from them may still overflow or underflow.
  auto derived = [&](const char* key, const char* what, double v, const char* unit) {
    if (!(std::isfinite(v) && v > 0.0))
      t.fail(key, std::string(what) + " = " + model::message_number(v) + " " + unit +
                      " follows from the values given: must be > 0 and finite");
  };
  derived(p.area_m2 ? "area" : "effective_diameter", "D' (effective diameter)", p.effective_diameter(), "m");
  derived(p.area_m2 ? "area" : "effective_diameter", "the area", p.area(), "m^2");
  derived(p.volume_m3 ? "volume" : p.density_kgpm3 ? "density" : "mass", "the projectile density",
          p.density(), "kg/m^3");
  return p;
}

}  // namespace

double ProjectileCase::effective_diameter() const {
  if (effective_diameter_m) return effective_diameter_m->value;
  return 2.0 * std::sqrt(area_m2->value / kPi);
}

double ProjectileCase::area() const {
  if (area_m2) return area_m2->value;
  const double d = effective_diameter_m->value;
  return kPi * d * d / 4.0;
}

double ProjectileCase::density() const {
  if (density_kgpm3) return density_kgpm3->value;
  if (volume_m3) return mass_kg.value / volume_m3->value;
  const double d = effective_diameter();
  return mass_kg.value / (kPi * d * d * d / 6.0);
}

namespace {

MaterialCase material_from(const detail::Value& root, const std::string& path) {
  TableReader t(root, path, "");
  const int version = detail::check_schema(t, {kMaterialSchema1, kMaterialSchema});
  t.reject_unknown({"schema", "name", "bulk_density", "friction_angle", "note"});
  MaterialCase m = read_material_fields(t, path, version);
  t.optional_string("note");
  return m;
}

MissionCase case_from(const detail::Value& root, const std::string& path) {
  TableReader t(root, path, "");
  const int version = detail::check_schema(t, {kCaseSchema1, kCaseSchema});
  if (version < 2 && t.has("measurement"))
    t.fail("measurement", "the [measurement] table needs schema = '" + std::string(kCaseSchema) + "'");
  t.reject_unknown({"schema", "mission", "event", "target", "note", "projectile", "impact",
                    "material", "measurement"});
  MissionCase c;
  c.file = path;
  c.schema_version = version;
  c.mission = t.required_string("mission");
  c.event = t.required_string("event");
  c.target = t.required_string("target");
  c.note = t.optional_string("note").value_or("");

  TableReader proj = t.sub_table("projectile");
  c.projectile = read_projectile(proj);

  TableReader impact = t.sub_table("impact");
  impact.reject_unknown({"speed", "gravity", "outside_model"});
  c.impact_speed_mps = impact.quantity("speed", "m/s", Range::non_negative);
  c.gravity_mps2 = impact.quantity("gravity", "m/s^2", Range::positive);
  if (impact.has("outside_model")) {
    if (version < 2)
      impact.fail("outside_model", "needs schema = '" + std::string(kCaseSchema) + "'");
    TableReader o = impact.sub_table("outside_model");
    o.reject_unknown({"reason", "source"});
    c.outside_model = OutsideModel{o.required_string("reason"), o.required_string("source")};
    if (c.outside_model->reason.empty()) o.fail("reason", "is empty: say what the model does not describe");
    if (c.outside_model->source.empty()) o.fail("source", "is empty: give the source");
  }

  TableReader mat = t.sub_table("material");
  if (mat.has("file")) {
    const std::string rel = mat.required_string("file");
    mat.reject_unknown({"file"});
    const fs::path p = fs::path(path).parent_path() / rel;
    std::error_code ec;   // a name too long for the system is an error code, not an exception
    const fs::file_status st = fs::status(p, ec);
    if (!fs::exists(st)) mat.fail("file", "file = '" + rel + "' does not exist (looked for " + p.string() + ")");
    if (fs::is_directory(st)) mat.fail("file", "file = '" + rel + "' is a directory (" + p.string() + "), not a material file");
    c.material = read_material_file(p.string());
  } else {
    mat.reject_unknown({"name", "bulk_density", "friction_angle"});
    c.material = read_material_fields(mat, path, version);
  }
  if (t.has("measurement")) {
    TableReader m = t.sub_table("measurement");
    m.reject_unknown({"depth_sigma", "duration_sigma", "velocity_sigma"});
    c.measurement.depth_sigma_m = m.optional_quantity("depth_sigma", "m", Range::positive);
    c.measurement.duration_sigma_s = m.optional_quantity("duration_sigma", "s", Range::positive);
    c.measurement.velocity_sigma_mps =
        m.optional_quantity("velocity_sigma", "m/s", Range::non_negative);
  }
  return c;
}

}  // namespace

MaterialCase read_material_file(const std::string& path) {
  return material_from(detail::parse_file(path), path);
}

MaterialCase parse_material_text(const std::string& text, const std::string& source) {
  return material_from(detail::parse_text(text, source), source);
}

MissionCase read_case_file(const std::string& path) {
  return case_from(detail::parse_file(path), path);
}

MissionCase parse_case_text(const std::string& text, const std::string& source) {
  return case_from(detail::parse_text(text, source), source);
}

std::vector<std::string> case_files(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const auto& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> here;
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file() && e.path().extension() == ".toml") here.push_back(e.path().string());
      if (here.empty()) throw CaseFileError(p + ": the folder holds no *.toml case file");
      std::sort(here.begin(), here.end());
      out.insert(out.end(), here.begin(), here.end());
    } else if (fs::is_regular_file(p, ec)) {
      out.push_back(p);
    } else {
      throw CaseFileError(p + ": no such file or folder");
    }
  }
  return out;
}

}  // namespace regolith::cases
