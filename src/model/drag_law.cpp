#include "regolith/model/drag_law.h"

#include <stdexcept>

#include "regolith/model/input_ranges.h"
#include "table1_laws.h"

namespace regolith::model {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr const char* kEq12Law = "sunday2022";

LawInfo info_of(const table1::Entry& e) {
  LawInfo info{e.name, e.reference, e.forces, e.needs_material, {}, e.uses_area,
               e.uses_projectile_density};
  for (const auto& p : e.parameters) info.parameters.push_back(p.info);
  return info;
}

const table1::Entry* find_entry(const std::string& name) {
  for (const auto& e : table1::entries())
    if (e.name == name) return &e;
  return nullptr;
}

std::string joined_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

const char* range_name(const table1::ParameterSpec& p) {
  return p.zero_allowed ? "law-param-or-zero" : "law-param";
}

std::string range_text(const table1::ParameterSpec& p) {
  return "must lie in " + model::range_text(input_range(range_name(p)), p.info.unit);
}

// Keys known to the law, defaults filled in, each value in range.
table1::ParameterValues checked_parameters(const table1::Entry& law,
                                           const std::map<std::string, double>& given) {
  std::vector<std::string> keys;
  for (const auto& p : law.parameters) keys.push_back(p.info.key);
  for (const auto& [key, value] : given) {
    (void)value;
    bool known = false;
    for (const auto& k : keys) known = known || k == key;
    if (!known)
      throw std::invalid_argument("law-param " + key + " is not a parameter of " + law.name +
                                  "; its parameters: " + joined_names(keys));
  }
  table1::ParameterValues values;
  for (const auto& p : law.parameters) {
    const auto it = given.find(p.info.key);
    if (it == given.end() && !p.info.default_value)
      throw std::invalid_argument("law-param " + p.info.key + " is required for " + law.name +
                                  ": " + range_text(p));
    const double v = it != given.end() ? it->second : *p.info.default_value;
    const std::string field = "law-param " + p.info.key;
    if (auto problem = range_problem(range_name(p), v, field, p.info.unit))
      throw std::invalid_argument(*problem);
    values[p.info.key] = v;
  }
  return values;
}

void check_context(const table1::Entry& law, const LawContext& ctx) {
  if (auto e = check_projectile(ctx.projectile)) throw std::invalid_argument(*e);
  if (auto e = check_positive_finite("gravity", ctx.gravity_mps2, "m/s^2"))
    throw std::invalid_argument(*e);
  if (!law.needs_material) return;
  if (!ctx.material)
    throw std::invalid_argument("law = " + law.name +
                                " needs the regolith material: give its friction angle and bulk "
                                "density");
  if (auto e = check_friction_angle_deg("friction-angle",
                                        ctx.material->friction_angle_rad * 180.0 / kPi))
    throw std::invalid_argument(*e);
  if (auto e = check_positive_finite("bulk-density", ctx.material->bulk_density_kgpm3, "kg/m^3"))
    throw std::invalid_argument(*e);
}
}  // namespace

const std::vector<LawInfo>& law_catalogue() {
  static const std::vector<LawInfo> laws = [] {
    std::vector<LawInfo> v;
    for (const auto& e : table1::entries()) v.push_back(info_of(e));
    // Listed so that help text names it; it takes the regular predict flags, not --law-param.
    // Its physical path uses the area and rho_p (Eqs. 10-11); its fit path neither.
    v.push_back({kEq12Law, "Sunday et al. 2022 Eq. 12", "f = f_o min(z / z_1, 1); b = 0; h = h",
                 false, {}, true, true});
    return v;
  }();
  return laws;
}

const LawInfo* find_law(const std::string& name) {
  for (const auto& l : law_catalogue())
    if (l.name == name) return &l;
  return nullptr;
}

std::unique_ptr<DragLaw> make_law(const std::string& name,
                                  const std::map<std::string, double>& params,
                                  const LawContext& ctx) {
  if (name == kEq12Law)
    throw std::invalid_argument(
        "law = sunday2022 is the default Eq. 12 law and takes no --law-param; it is predicted by "
        "its closed forms");
  const table1::Entry* law = find_entry(name);
  if (!law) {
    std::vector<std::string> names;
    for (const auto& l : law_catalogue()) names.push_back(l.name);
    throw std::invalid_argument("law = " + name + " is unknown; known laws: " +
                                joined_names(names));
  }
  const table1::ParameterValues values = checked_parameters(*law, params);
  check_context(*law, ctx);
  return law->build(values, ctx);
}

}  // namespace regolith::model
