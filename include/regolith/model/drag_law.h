// Drag laws of the general form m z'' = m g - f(z) - b(z) z' - h(z) z'^2 (paper Eq. 1, Table 1),
// for the ODE path. The Eq. 12 law is one of them ("sunday2022"); the others are the nine models
// of the paper's Table 1, as specified in ../shared/paper/DRAG-LAWS.md (see docs/drag-laws.md).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "regolith/model/parameters.h"

namespace regolith::model {

// What a law may draw on besides its own constants.
struct LawContext {
  Projectile projectile;
  std::optional<Material> material;   // laws written with mu and rho_g need it
  double gravity_mps2 = 0.0;
};

class DragLaw {
 public:
  virtual ~DragLaw() = default;
  virtual std::string name() const = 0;
  virtual double friction_N(double z_m) const = 0;              // f(z)
  virtual double viscous_kgps(double /*z_m*/) const { return 0.0; }   // b(z)
  virtual double inertial_kgpm(double /*z_m*/) const { return 0.0; }  // h(z)
  // Depths where f, b or h are not smooth (the integrator restarts there).
  virtual std::vector<double> kinks_m() const { return {}; }
  // True when the law predicts that the projectile never stops, whatever its speed
  // (e.g. saturated friction below the weight).
  virtual bool never_arrests() const { return false; }
  // Depth of arrest by the law's own closed form or a bracketed root of its energy equation
  // (infinity when it never arrests), where one is implemented; used to check the ODE and to
  // size its depth limit.
  virtual std::optional<double> closed_form_depth_m(double /*impact_speed_mps*/) const {
    return std::nullopt;
  }
};

// One constant of a law: its key for --law-param, unit, default and meaning.
struct LawParameterInfo {
  std::string key;
  std::string unit;
  std::optional<double> default_value;   // none: required
  std::string meaning;
};

struct LawInfo {
  std::string name;          // --law NAME
  std::string reference;     // paper Table 1 row and source
  std::string forces;        // f, b, h in words
  bool needs_material = false;
  std::vector<LawParameterInfo> parameters;
  // Projectile inputs beyond mass and diameter that the law uses; an input a law does not use is
  // reported as a warning, never ignored silently.
  bool uses_area = false;
  bool uses_projectile_density = false;
};

const std::vector<LawInfo>& law_catalogue();
const LawInfo* find_law(const std::string& name);

// Builds a law. Throws std::invalid_argument with one line naming the key (or the law), its
// value and the accepted range on bad input: unknown law, unknown key, out-of-range value,
// missing material.
std::unique_ptr<DragLaw> make_law(const std::string& name,
                                  const std::map<std::string, double>& params,
                                  const LawContext& ctx);

}  // namespace regolith::model
