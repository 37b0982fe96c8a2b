#include "regolith/cases/constants_file.h"

#include "regolith/util/errors.h"
#include "regolith/util/output_transaction.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "regolith/model/parameters.h"
#include "toml_fields.h"

namespace regolith::cases {

using detail::TableReader;
using detail::Value;

namespace {

ConstantsFile parse_constants(const Value& root, const std::string& path);

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);   // shortest round-trip form
  std::string s(buf, r.ptr);
  // TOML reads "4" as an integer and "inf" not at all; the reader accepts integers, and no
  // written number is infinite (checked by the caller's values being finite).
  return s;
}

double positive(TableReader& t, const std::string& key) {
  const double x = t.required_number(key);
  if (!(x > 0.0)) t.fail(key, key + " = " + model::message_number(x) + " is out of range: must be > 0");
  return x;
}

// A 3x3 covariance: an array of three arrays of three numbers, symmetric (to 1e-12 of the
// diagonal scale, the rounding of a printed matrix), non-negative diagonal, |correlation| <= 1.
void read_covariance(TableReader& t, const std::string& key, double (&c)[3][3]) {
  const Value* v = t.find(key);
  if (!v) return;   // absent: exact (zero)
  auto bad = [&](const std::string& why) { t.fail_at(*v, t.field(key), why); };
  if (!v->is_array() || v->as_array().size() != 3) bad("must be an array of 3 rows of 3 numbers");
  for (int i = 0; i < 3; ++i) {
    const Value& row = v->as_array()[i];
    if (!row.is_array() || row.as_array().size() != 3) bad("must be an array of 3 rows of 3 numbers");
    for (int j = 0; j < 3; ++j) {
      const Value& x = row.as_array()[j];
      if (!x.is_integer() && !x.is_floating())
        bad("row " + std::to_string(i + 1) + " holds a value that is not a number");
      c[i][j] = t.number_value(x, t.field(key) + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (c[i][i] < 0.0) bad("diagonal element " + std::to_string(i + 1) + " = " + model::message_number(c[i][i]) + " is negative");
    for (int j = 0; j < i; ++j) {
      const double scale = std::sqrt(c[i][i] * c[j][j]);
      if (std::fabs(c[i][j] - c[j][i]) > 1e-12 * std::max(scale, 1e-300))
        bad("is not symmetric (element " + std::to_string(i + 1) + "," + std::to_string(j + 1) + ")");
      if (std::fabs(c[i][j]) > scale * (1.0 + 1e-9))   // 1e-9: rounding of printed elements
        bad("element " + std::to_string(i + 1) + "," + std::to_string(j + 1) +
            " exceeds the product of the standard deviations (correlation beyond 1)");
    }
  }
}

void append_covariance(std::string& s, const char* order, const double (&c)[3][3]) {
  s += "# order: ";
  s += order;
  s += "\ncovariance = [\n";
  for (int i = 0; i < 3; ++i)
    s += "  [" + num(c[i][0]) + ", " + num(c[i][1]) + ", " + num(c[i][2]) + "],\n";
  s += "]\n";
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') q += '\\';
    if (ch == '\n') { q += "\\n"; continue; }
    q += ch;
  }
  return q + "\"";
}

}  // namespace

ConstantsFile read_constants_file(const std::string& path) {
  return parse_constants(detail::parse_file(path), path);
}

ConstantsFile parse_constants_text(const std::string& text, const std::string& source) {
  return parse_constants(detail::parse_text(text, source), source);
}

namespace {
ConstantsFile parse_constants(const Value& root, const std::string& path) {
  TableReader t(root, path, "");
  detail::check_schema(t, {kConstantsSchema});
  t.reject_unknown({"schema", "method", "source", "scaling", "fit", "derived_at", "summary"});
  ConstantsFile c;
  c.method = t.optional_string("method").value_or("");
  c.scaling.source = t.optional_string("source").value_or(path);

  TableReader s = t.sub_table("scaling");
  s.reject_unknown({"alpha", "eta", "z1_ratio", "covariance"});
  c.scaling.value.alpha = positive(s, "alpha");
  c.scaling.value.eta = positive(s, "eta");
  c.scaling.value.z1_ratio = positive(s, "z1_ratio");
  read_covariance(s, "covariance", c.scaling.covariance);

  if (t.has("fit")) {
    TableReader f = t.sub_table("fit");
    f.reject_unknown({"f0_prime_kg", "h_prime_kg", "z1_ratio", "covariance"});
    FitConstantsWithCovariance fit;
    fit.value.f0_prime_kg = positive(f, "f0_prime_kg");
    fit.value.h_prime_kg = positive(f, "h_prime_kg");
    fit.value.z1_ratio = positive(f, "z1_ratio");
    read_covariance(f, "covariance", fit.covariance);
    c.fit = fit;
    if (!t.has("derived_at")) t.fail("derived_at", "is required with [fit]");
  }
  if (t.has("derived_at")) {
    TableReader d = t.sub_table("derived_at");
    d.reject_unknown({"friction_angle_deg", "bulk_density_kgpm3", "projectile_mass_kg",
                      "projectile_diameter_m", "projectile_density_kgpm3"});
    DerivedAt a;
    a.friction_angle_deg = d.required_number("friction_angle_deg");
    if (auto msg = model::check_friction_angle_deg("friction_angle_deg", a.friction_angle_deg))
      d.fail("friction_angle_deg", *msg);
    a.bulk_density_kgpm3 = positive(d, "bulk_density_kgpm3");
    a.projectile_mass_kg = positive(d, "projectile_mass_kg");
    a.projectile_diameter_m = positive(d, "projectile_diameter_m");
    a.projectile_density_kgpm3 = positive(d, "projectile_density_kgpm3");
    c.derived_at = a;
  }
  if (t.has("summary")) {
    TableReader m = t.sub_table("summary");
    m.reject_unknown({"points", "fr_min", "fr_max", "residual_sigma"});
    FitSummary s;
    const double points = m.required_number("points");
    if (!(points >= 0.0 && points <= 1e9 && points == std::floor(points)))
      m.fail("points", "points = " + model::message_number(points) +
                           " is out of range: a whole number in [0, 1e9]");
    s.points = static_cast<int>(points);
    s.fr_min = m.required_number("fr_min");
    s.fr_max = m.required_number("fr_max");
    s.residual_sigma = m.required_number("residual_sigma");
    c.summary = s;
  }
  return c;
}
}  // namespace

std::string format_constants_file(const ConstantsFile& c) {
  std::string s;
  s += "# regolith constants file (docs/calibration.md)\n";
  s += "schema = \"" + std::string(kConstantsSchema) + "\"\n";
  if (!c.method.empty()) s += "method = " + quoted(c.method) + "\n";
  if (!c.scaling.source.empty()) s += "source = " + quoted(c.scaling.source) + "\n";
  s += "\n# Eq. 12 scaling constants: f_o = alpha mu sqrt(rho_p rho_g) g A z_1, h = eta mu rho_g A,\n"
       "# z_1 = z1_ratio D (paper Eqs. 10-12)\n[scaling]\n";
  s += "alpha = " + num(c.scaling.value.alpha) + "\n";
  s += "eta = " + num(c.scaling.value.eta) + "\n";
  s += "z1_ratio = " + num(c.scaling.value.z1_ratio) + "\n";
  append_covariance(s, "alpha, eta, z1_ratio", c.scaling.covariance);
  if (c.fit) {
    s += "\n# Froude-form fit (paper Sect. 3.1): f_o = f'_o g, h = h' / D, z_1 = z'_1 D\n[fit]\n";
    s += "f0_prime_kg = " + num(c.fit->value.f0_prime_kg) + "\n";
    s += "h_prime_kg = " + num(c.fit->value.h_prime_kg) + "\n";
    s += "z1_ratio = " + num(c.fit->value.z1_ratio) + "\n";
    append_covariance(s, "f0_prime_kg, h_prime_kg, z1_ratio", c.fit->covariance);
  }
  if (c.derived_at) {
    const DerivedAt& a = *c.derived_at;
    s += "\n# alpha and eta derived from the fit at this material and projectile\n[derived_at]\n";
    s += "friction_angle_deg = " + num(a.friction_angle_deg) + "\n";
    s += "bulk_density_kgpm3 = " + num(a.bulk_density_kgpm3) + "\n";
    s += "projectile_mass_kg = " + num(a.projectile_mass_kg) + "\n";
    s += "projectile_diameter_m = " + num(a.projectile_diameter_m) + "\n";
    s += "projectile_density_kgpm3 = " + num(a.projectile_density_kgpm3) + "\n";
  }
  if (c.summary) {
    s += "\n[summary]\n";
    s += "points = " + std::to_string(c.summary->points) + "\n";
    s += "fr_min = " + num(c.summary->fr_min) + "\n";
    s += "fr_max = " + num(c.summary->fr_max) + "\n";
    s += "residual_sigma = " + num(c.summary->residual_sigma) + "   # [D] of z_stop / D\n";
  }
  return s;
}

void write_constants_file(const std::string& path, const ConstantsFile& c) {
  util::OutputTransaction tx;
  try {
    tx.declare("constants file", path);
    tx.stage(path, format_constants_file(c));
    tx.commit();
  } catch (const util::InputError& e) {
    throw CaseFileError(e.what());
  }
}

}  // namespace regolith::cases
