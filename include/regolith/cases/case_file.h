// Mission-case files (docs/mission-cases.md): one TOML file per impact event, every number with its
// unit, its source and whether it is an assumption. Reading validates everything before any result
// is computed: an unknown key, a missing field, a wrong unit, a wrong type or an out-of-range value
// is a CaseFileError whose one-line message names the file, the line and the field.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace regolith::cases {

struct CaseFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Schema names written in every file's `schema` key. Version 2 adds what a forecast needs (the
// bulk density's spread, the measurement's accuracy); a reader accepts both versions, and a
// version-2 field in a version-1 file is an error that names the version it needs.
inline constexpr const char* kCaseSchema = "regolith-case-2";
inline constexpr const char* kCaseSchema1 = "regolith-case-1";
inline constexpr const char* kMaterialSchema = "regolith-material-2";
inline constexpr const char* kMaterialSchema1 = "regolith-material-1";

// One number of a case file, in the unit the schema fixes for it (SI; degrees for angles).
struct Sourced {
  double value = 0.0;
  std::string source;          // citation or derivation; never empty
  bool assumption = false;     // the number is assumed, not measured or published for this case
  std::string note;
  // Version 2, the bulk density only: its 1-sigma spread, and the range it may take (min <=
  // value <= max); the source covers them too.
  std::optional<double> sigma;
  std::optional<double> min, max;
};

// A range of one quantity (the friction angle), min <= max.
struct SourcedRange {
  double min = 0.0;
  double max = 0.0;
  std::string source;
  bool assumption = false;
  std::string note;
};

struct MaterialCase {
  std::string name;
  std::string file;                 // where it was read (the case file when given inline)
  Sourced bulk_density_kgpm3;       // regolith bulk density rho_g
  SourcedRange friction_angle_deg;  // internal friction angle phi, in (0, 90)
};

// The projectile facing the surface. Exactly one of area / effective_diameter is given (the other
// follows from D' = 2 sqrt(A / pi), paper Sect. 4.2 after Kang et al. 2018), and one of
// density / volume (a sphere may give neither: its volume is pi D'^3 / 6).
struct ProjectileCase {
  std::string shape;                          // sphere, box, cylinder or other (descriptive)
  Sourced mass_kg;
  std::optional<Sourced> area_m2;
  std::optional<Sourced> effective_diameter_m;
  std::optional<Sourced> density_kgpm3;
  std::optional<Sourced> volume_m3;

  double effective_diameter() const;   // [m]
  double area() const;                 // [m^2]
  double density() const;              // [kg/m^3] projectile bulk density rho_p
};

// Version 2: the accuracy the mission expects of its measurement (each optional).
struct MeasurementCase {
  std::optional<Sourced> depth_sigma_m;
  std::optional<Sourced> duration_sigma_s;
  std::optional<Sourced> velocity_sigma_mps;
};

// Version 2: an event the model does not describe (a rebound, a boulder): the model assumes a
// projectile that comes to rest in a granular near-continuum (paper Sects. 1 and 4.2).
struct OutsideModel {
  std::string reason;   // e.g. "hit a boulder and rebounded"
  std::string source;
};

struct MissionCase {
  std::string file;
  int schema_version = 2;
  std::string mission, event, target, note;
  ProjectileCase projectile;
  Sourced impact_speed_mps;     // v_c at first contact
  Sourced gravity_mps2;
  std::optional<OutsideModel> outside_model;   // [impact] outside_model
  MaterialCase material;
  MeasurementCase measurement;
};

// Reads one case file; a `[material] file = "..."` is resolved relative to the case file's folder.
// A folder, a missing or unreadable file, a file larger or more deeply nested than the schema
// allows many times over (64 KiB, 4 KiB a line), and a number beyond the range of a double are
// CaseFileErrors like any other.
MissionCase read_case_file(const std::string& path);
MaterialCase read_material_file(const std::string& path);
// The same from a file's text; `source` names it in messages (and locates a material file).
MissionCase parse_case_text(const std::string& text, const std::string& source);
MaterialCase parse_material_text(const std::string& text, const std::string& source);

// The case files named on the command line: a file is taken as it is, a folder contributes its
// *.toml files (not its subfolders, where material files live), sorted by name. Throws
// CaseFileError when a path does not exist or a folder holds no case file.
std::vector<std::string> case_files(const std::vector<std::string>& paths);

}  // namespace regolith::cases
