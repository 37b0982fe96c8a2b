// Mission-case files: the shipped Table 2 cases reproduce the paper's Froude numbers, the band is
// the closed form at the range's ends, and every kind of bad file is rejected with its file, line
// and field.
#include "regolith/cases/case_file.h"
#include "regolith/cases/case_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/eq12_duration.h"

namespace regolith::cases {
namespace {

const std::string kCases = std::string(REGOLITH_SOURCE_DIR) + "/mission_cases/";

struct Table2Row {
  const char* file;
  double d_eff_m;   // printed D'
  double froude;    // printed ~Fr
};
// Sunday et al. 2022, Table 2.
const Table2Row kTable2[] = {
    {"hayabusa2-mascot.toml", 0.32, 18},
    {"osiris-rex-tagsam.toml", 0.30, 24},
    {"mmx-rover.toml", 0.44, 10},
    {"mmx-sampler.toml", 0.02, 0.1},
    {"hera-juventas.toml", 0.16, 35},
};

TEST(MissionCases, Table2FroudeNumbersReproduced) {
  for (const auto& row : kTable2) {
    const MissionCase c = read_case_file(kCases + row.file);
    const CaseRow r = evaluate_case(c);
    // Table 2 prints D' to two decimals and Fr to one or two significant figures from rounded
    // inputs: 0.005 m and 10 % cover the rounding (0.0913 prints as ~0.1, 9.73 as ~10).
    EXPECT_NEAR(r.d_eff_m, row.d_eff_m, 0.005) << row.file;
    EXPECT_NEAR(r.froude, row.froude, 0.1 * row.froude) << row.file;
    EXPECT_STREQ(r.validity.c_str(), r.froude <= 10 ? "tested" : "extrapolated") << row.file;
    // Masses are not in the paper: every one must be marked as an assumption.
    EXPECT_TRUE(c.projectile.mass_kg.assumption) << row.file;
    EXPECT_FALSE(c.projectile.mass_kg.source.empty()) << row.file;
  }
}

TEST(MissionCases, EveryShippedFileReads) {
  const auto files = case_files({kCases});
  EXPECT_GE(files.size(), 6u);
  for (const auto& f : files) EXPECT_NO_THROW(read_case_file(f)) << f;
  for (const char* m : {"glass-beads", "ryugu", "bennu", "phobos", "didymos"})
    EXPECT_NO_THROW(read_material_file(kCases + "materials/" + m + ".toml")) << m;
}

TEST(MissionCases, EffectiveDiameterFromArea) {
  const MissionCase c = read_case_file(kCases + "hayabusa2-mascot.toml");
  const double a = 0.295 * 0.275;
  EXPECT_DOUBLE_EQ(c.projectile.area(), a);
  EXPECT_DOUBLE_EQ(c.projectile.effective_diameter(), 2.0 * std::sqrt(a / M_PI));
  EXPECT_DOUBLE_EQ(c.projectile.density(), 9.8 / (0.295 * 0.275 * 0.195));
}

// The band is the closed form at the ends of the angle range (the depth falls with the angle),
// ordered, and the duration band contains the ends' durations.
TEST(MissionCases, BandIsTheClosedFormAtTheRangeEnds) {
  for (const auto& f : case_files({kCases})) {
    const MissionCase c = read_case_file(f);
    const CaseRow r = evaluate_case(c);
    EXPECT_LE(r.z_stop_lo_m, r.z_stop_hi_m) << f;
    EXPECT_LE(r.t_stop_lo_s, r.t_stop_hi_s) << f;
    model::Projectile p{c.projectile.mass_kg.value, c.projectile.effective_diameter(),
                        c.projectile.area(), c.projectile.density()};
    auto at = [&](double phi_deg) {
      const model::Material m{phi_deg * M_PI / 180.0, c.material.bulk_density_kgpm3.value};
      return model::scaled(model::physical_drag(p, m, c.gravity_mps2.value));
    };
    const double D = p.diameter_m, T = std::sqrt(D / c.gravity_mps2.value);
    const auto lo = at(c.material.friction_angle_deg.max), hi = at(c.material.friction_angle_deg.min);
    EXPECT_EQ(r.z_stop_lo_m, model::depth_scaled(lo, r.froude) * D) << f;
    EXPECT_EQ(r.z_stop_hi_m, model::depth_scaled(hi, r.froude) * D) << f;
    EXPECT_LE(r.t_stop_lo_s, model::duration_scaled(lo, r.froude) * T) << f;
    EXPECT_GE(r.t_stop_hi_s, model::duration_scaled(hi, r.froude) * T) << f;
    EXPECT_FALSE(std::isnan(r.z_stop_lo_m + r.z_stop_hi_m + r.t_stop_lo_s + r.t_stop_hi_s)) << f;
  }
}

TEST(MissionCases, ValidityBoundaryIsFroudeTen) {
  EXPECT_STREQ(validity_of(10.0), "tested");
  EXPECT_STREQ(validity_of(std::nextafter(10.0, 11.0)), "extrapolated");
  EXPECT_STREQ(validity_of(0.0), "tested");
}

// ---------------------------------------------------------------------------------------------
// Bad files.

const char* kGood = R"(schema = "regolith-case-1"
mission = "M"
event = "E"
target = "T"

[projectile]
shape = "box"
mass = { value = 10, unit = "kg", source = "s", assumption = true }
area = { value = 0.08, unit = "m^2", source = "s" }
volume = { value = 0.016, unit = "m^3", source = "s" }

[impact]
speed = { value = 0.12, unit = "m/s", source = "s" }
gravity = { value = 1.4e-4, unit = "m/s^2", source = "s" }

[material]
name = "regolith"
bulk_density = { value = 1190, unit = "kg/m^3", source = "s" }
friction_angle = { min = 30, max = 40, unit = "deg", source = "s" }
)";

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "regolith_case_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// The message of reading `text`, which must fail, whatever it starts with.
std::string rejection_any(const std::string& name, const std::string& text) {
  try {
    read_case_file(write_temp(name, text));
  } catch (const CaseFileError& e) {
    return e.what();
  }
  return "accepted";
}

// The message of reading `text`, which must fail.
std::string rejection(const std::string& name, const std::string& text) {
  const std::string path = write_temp(name, text);
  try {
    read_case_file(path);
  } catch (const CaseFileError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(path + " line ", 0), 0u) << m;   // starts with the file and a line
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;   // one line
    return m.substr(path.size() + 1);
  }
  ADD_FAILURE() << name << " was accepted";
  return "";
}

TEST(CaseFileErrors, GoodFileReads) {
  const MissionCase c = read_case_file(write_temp("good.toml", kGood));
  EXPECT_EQ(c.material.name, "regolith");
  EXPECT_EQ(c.material.friction_angle_deg.max, 40.0);
  EXPECT_TRUE(c.projectile.mass_kg.assumption);
  EXPECT_FALSE(c.projectile.area_m2->assumption);
}

TEST(CaseFileErrors, WrongUnit) {
  EXPECT_EQ(rejection("unit.toml", replaced(kGood, "unit = \"kg\"", "unit = \"g\"")),
            "line 8: projectile.mass.unit: unit = 'g' is not accepted; use 'kg'");
}

TEST(CaseFileErrors, UnknownKeys) {
  EXPECT_EQ(rejection("root.toml", replaced(kGood, "target = \"T\"", "target = \"T\"\ncolour = 1")),
            "line 5: colour: is not a known key; accepted: schema, mission, event, target, note, "
            "projectile, impact, material, measurement");
  EXPECT_EQ(rejection("impact.toml", replaced(kGood, "[impact]", "[impact]\nspeeed = 3")),
            "line 13: impact.speeed: is not a known key; accepted: speed, gravity, outside_model");
  EXPECT_EQ(rejection("quantity.toml", replaced(kGood, "source = \"s\", assumption", "source = \"s\", asumption")),
            "line 8: projectile.mass.asumption: is not a known key; accepted: value, unit, source, "
            "assumption, note");
}

TEST(CaseFileErrors, MissingFields) {
  EXPECT_EQ(rejection("speed.toml", replaced(kGood, "speed = { value = 0.12, unit = \"m/s\", source = \"s\" }\n", "")),
            "line 12: impact.speed: is required");
  EXPECT_EQ(rejection("source.toml", replaced(kGood, "unit = \"m/s^2\", source = \"s\"", "unit = \"m/s^2\"")),
            "line 14: impact.gravity.source: is required");
  EXPECT_EQ(rejection("area.toml", replaced(kGood, "area = { value = 0.08, unit = \"m^2\", source = \"s\" }\n", "")),
            "line 6: projectile.area: is required (m^2), or effective_diameter (m)");
}

TEST(CaseFileErrors, WrongTypesAndRanges) {
  EXPECT_EQ(rejection("type.toml", replaced(kGood, "value = 0.12", "value = \"fast\"")),
            "line 13: impact.speed.value: is a string; expected a number");
  EXPECT_EQ(rejection("neg.toml", replaced(kGood, "value = 1.4e-4", "value = -1.4e-4")),
            "line 14: impact.gravity.value: value = -0.00014 is out of range: must be > 0");
  EXPECT_EQ(rejection("angle.toml", replaced(kGood, "max = 40", "max = 95")),
            "line 19: material.friction_angle.max: value = 95 is out of range: must lie in (0, 90) deg");
  EXPECT_EQ(rejection("order.toml", replaced(kGood, "min = 30, max = 40", "min = 40, max = 30")),
            "line 19: material.friction_angle.min: min = 40 exceeds max = 30");
  EXPECT_EQ(rejection("both.toml", replaced(kGood, "[projectile]", "[projectile]\neffective_diameter = { value = 0.3, unit = \"m\", source = \"s\" }")),
            "line 7: projectile.effective_diameter: give area or effective_diameter, not both "
            "(D' = 2 sqrt(A/pi))");
  EXPECT_EQ(rejection("schema.toml", replaced(kGood, "regolith-case-1", "regolith-case-9")),
            "line 1: schema: schema = 'regolith-case-9' is not accepted here; expected "
            "'regolith-case-1' or 'regolith-case-2'");
}

TEST(CaseFileErrors, SyntaxErrorNamesItsLine) {
  const std::string m = rejection("syntax.toml", replaced(kGood, "event = \"E\"", "event = "));
  EXPECT_EQ(m.rfind("line 3: TOML syntax: ", 0), 0u) << m;
}

TEST(CaseFileErrors, MaterialFileAndFolder) {
  const std::string only_file = replaced(
      replaced(replaced(kGood, "name = \"regolith\"", "file = \"no-such.toml\""),
               "bulk_density = { value = 1190, unit = \"kg/m^3\", source = \"s\" }\n", ""),
      "friction_angle = { min = 30, max = 40, unit = \"deg\", source = \"s\" }\n", "");
  EXPECT_EQ(rejection("nofile.toml", only_file).rfind("line 17: material.file: file = 'no-such.toml' does not exist", 0), 0u);
  const std::string mixed = replaced(kGood, "name = \"regolith\"", "file = \"no-such.toml\"");
  EXPECT_EQ(rejection("mixed.toml", mixed),
            "line 18: material.bulk_density: is not a known key; accepted: file");
  EXPECT_THROW(case_files({"/no/such/folder"}), CaseFileError);
}

TEST(CaseFileErrors, NumbersBeyondADoubleAreNamedNotClamped) {
  // 1e309 was read as 1.8e308 without a word.
  EXPECT_EQ(rejection("huge.toml", replaced(kGood, "value = 1190", "value = 1e309")),
            "line 18: material.bulk_density.value: 1e309 is out of the range of a double "
            "(magnitude up to 1.8e308, down to 4.9e-324, or 0)");
  EXPECT_EQ(rejection("tiny.toml", replaced(kGood, "value = 0.12", "value = 1e-400")),
            "line 13: impact.speed.value: 1e-400 is out of the range of a double "
            "(magnitude up to 1.8e308, down to 4.9e-324, or 0)");
  EXPECT_EQ(rejection("int.toml", replaced(kGood, "value = 1190", "value = 99_999_999_999_999_999_999")),
            "line 18: material.bulk_density.value: 99999999999999999999 is out of the range of a "
            "64-bit integer (write it as a float, e.g. 1e19)");
  // The largest double itself is a number.
  const std::string path = write_temp("max.toml", replaced(kGood, "value = 1190", "value = 1.7976931348623157e308"));
  EXPECT_EQ(read_case_file(path).material.bulk_density_kgpm3.value, 1.7976931348623157e308);
}

TEST(CaseFileErrors, DerivedSizesThatOverflowAreNamed) {
  EXPECT_EQ(rejection("dense.toml", replaced(kGood, "value = 0.016", "value = 1e-320")),
            "line 10: projectile.volume: the projectile density = inf kg/m^3 follows from the "
            "values given: must be > 0 and finite");
}

TEST(CaseFileErrors, AFolderAnEmptyFileAndDevNullAreNamed) {
  // A folder gave "TOML: std::bad_alloc".
  const std::string dir = ::testing::TempDir() + "regolith-case-dir-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  auto message = [](const std::string& p) {
    try {
      read_material_file(p);
    } catch (const CaseFileError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(dir), dir + " is a directory, not a file");
  EXPECT_EQ(message(dir + "/none.toml"), dir + "/none.toml does not exist");
  EXPECT_EQ(message("/dev/null"), "/dev/null line 1: schema: is required");
  std::filesystem::remove_all(dir);
}

TEST(CaseFileErrors, SizesBeyondTheSchemaAreRejectedBeforeParsing) {
  // A 1 MB array took over 20 s to reject (toml11 copies a value's whole line for each value).
  const std::string big = std::string(kGood) + "# " + std::string(70000, 'x') + "\n";
  EXPECT_NE(rejection_any("big.toml", big).find("bytes; a file of this schema is a few kilobytes (at most 65536 accepted)"),
            std::string::npos);
  std::string row = "a = [";
  for (int i = 0; i < 17; ++i) row += "1, ";
  EXPECT_EQ(rejection("array.toml", std::string(kGood) + row + "]\n"),
            "line 20: an array holds more than 16 values (no field of this schema takes more than 3)");
  EXPECT_EQ(rejection("deep.toml", std::string(kGood) + "a = [[[[[1]]]]]\n"),
            "line 20: values are nested more than 4 deep (no field of this schema is)");
  EXPECT_EQ(rejection("line.toml", std::string(kGood) + "note = \"" + std::string(5000, 'n') + "\"\n"),
            "line 20: the line is 5009 bytes long (at most 4096 accepted)");
  // Brackets and commas inside strings and comments are not values.
  const std::string path = write_temp("strings.toml", replaced(kGood, "source = \"s\" }\n\n[impact]",
                                                            "source = \"[[[[[,,,,]]\" } # [[[[[\n\n[impact]"));
  EXPECT_NO_THROW(read_case_file(path));
}

// ---------------------------------------------------------------------------------------------
// Schema version 2: the bulk density's spread and the measurement's accuracy.

std::string version2(std::string text) {
  text = replaced(text, "regolith-case-1", "regolith-case-2");
  return replaced(text, "bulk_density = { value = 1190,",
                  "bulk_density = { value = 1190, sigma = 120, min = 900, max = 1500,") +
         "\n[measurement]\n"
         "depth_sigma = { value = 0.01, unit = \"m\", source = \"s\", assumption = true }\n"
         "duration_sigma = { value = 0.4, unit = \"s\", source = \"s\" }\n";
}

TEST(CaseFileVersion2, SpreadAndMeasurementAreRead) {
  const MissionCase c = read_case_file(write_temp("v2.toml", version2(kGood)));
  EXPECT_EQ(c.schema_version, 2);
  ASSERT_TRUE(c.material.bulk_density_kgpm3.sigma);
  EXPECT_EQ(*c.material.bulk_density_kgpm3.sigma, 120.0);
  EXPECT_EQ(*c.material.bulk_density_kgpm3.min, 900.0);
  EXPECT_EQ(*c.material.bulk_density_kgpm3.max, 1500.0);
  ASSERT_TRUE(c.measurement.depth_sigma_m);
  EXPECT_EQ(c.measurement.depth_sigma_m->value, 0.01);
  EXPECT_TRUE(c.measurement.depth_sigma_m->assumption);
  EXPECT_EQ(c.measurement.duration_sigma_s->value, 0.4);
  EXPECT_FALSE(c.measurement.velocity_sigma_mps);
  // Version 1 still reads, without either.
  const MissionCase v1 = read_case_file(write_temp("v1.toml", kGood));
  EXPECT_EQ(v1.schema_version, 1);
  EXPECT_FALSE(v1.material.bulk_density_kgpm3.sigma);
  EXPECT_FALSE(v1.measurement.depth_sigma_m);
}

TEST(CaseFileVersion2, Version2FieldsInAVersion1FileNameTheVersion) {
  EXPECT_EQ(rejection("v1spread.toml", replaced(kGood, "bulk_density = { value = 1190,",
                                                "bulk_density = { value = 1190, sigma = 100,")),
            "line 18: material.bulk_density: sigma needs schema version 2 (schema = "
            "'regolith-material-2' or 'regolith-case-2')");
  EXPECT_EQ(rejection("v1measure.toml", std::string(kGood) + "\n[measurement]\n"
                                        "depth_sigma = { value = 0.01, unit = \"m\", source = \"s\" }\n"),
            "line 21: measurement: the [measurement] table needs schema = 'regolith-case-2'");
}

TEST(CaseFileVersion2, AnEventOutsideTheModelSaysWhy) {
  const std::string v2 = version2(kGood);
  const std::string outside = replaced(v2, "gravity = { value = 1.4e-4, unit = \"m/s^2\", source = \"s\" }",
                                       "gravity = { value = 1.4e-4, unit = \"m/s^2\", source = \"s\" }\n"
                                       "outside_model = { reason = \"rebounded\", source = \"a paper\" }");
  const MissionCase c = read_case_file(write_temp("outside.toml", outside));
  ASSERT_TRUE(c.outside_model);
  EXPECT_EQ(c.outside_model->reason, "rebounded");
  EXPECT_EQ(evaluate_case(c).outside_model, "rebounded");
  EXPECT_FALSE(read_case_file(write_temp("inside.toml", v2)).outside_model);
  const std::string outside_v1 =
      replaced(kGood, "gravity = { value = 1.4e-4, unit = \"m/s^2\", source = \"s\" }",
               "gravity = { value = 1.4e-4, unit = \"m/s^2\", source = \"s\" }\n"
               "outside_model = { reason = \"rebounded\", source = \"a paper\" }");
  EXPECT_NE(rejection("outside1.toml", outside_v1)
                .find("impact.outside_model: needs schema = 'regolith-case-2'"),
            std::string::npos);
  EXPECT_NE(rejection("outside_empty.toml", replaced(outside, "reason = \"rebounded\"", "reason = \"\""))
                .find("impact.outside_model.reason: is empty"),
            std::string::npos);
  EXPECT_NE(rejection("outside_nosource.toml", replaced(outside, ", source = \"a paper\"", ""))
                .find("impact.outside_model.source"),
            std::string::npos);
}

TEST(CaseFileVersion2, BadSpreadsAndAccuraciesAreRejected) {
  const std::string good = version2(kGood);
  EXPECT_EQ(rejection("v2minmax.toml", replaced(good, "min = 900, max = 1500", "min = 1200, max = 1500")),
            "line 18: material.bulk_density.min: min = 1200 and max = 1500 must hold value = 1190 "
            "(min <= value <= max)");
  EXPECT_EQ(rejection("v2half.toml", replaced(good, "min = 900, max = 1500,", "min = 900,")),
            "line 18: material.bulk_density.max: is required with min");
  EXPECT_NE(rejection("v2neg.toml", replaced(good, "sigma = 120", "sigma = -1")).find("sigma"),
            std::string::npos);
  EXPECT_NE(rejection("v2zero.toml", replaced(good, "value = 0.01, unit = \"m\"", "value = 0, unit = \"m\""))
                .find("measurement.depth_sigma.value"),
            std::string::npos);
  EXPECT_NE(rejection("v2unit.toml", replaced(good, "value = 0.4, unit = \"s\"", "value = 0.4, unit = \"ms\""))
                .find("measurement.duration_sigma.unit: unit = 'ms' is not accepted; use 's'"),
            std::string::npos);
  EXPECT_NE(rejection("v2key.toml", good + "speed_sigma = 1\n").find("speed_sigma: is not a known key"),
            std::string::npos);
}

}  // namespace
}  // namespace regolith::cases
