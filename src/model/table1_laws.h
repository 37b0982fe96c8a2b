// The nine drag laws of the paper's Table 1 (DRAG-LAWS.md), as entries that drag_law.cpp turns
// into the public catalogue and make_law(). Private to the model layer: callers build laws through
// make_law(), which validates the parameters before an entry's build function sees them.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "regolith/model/drag_law.h"

namespace regolith::model::table1 {

// One constant of a law and the range make_law() accepts for it.
struct ParameterSpec {
  LawParameterInfo info;
  bool zero_allowed = false;   // accepted range: >= 0 (a drag term that may be switched off)
                               // instead of > 0
};

// Every key of the law, present, finite and in range (make_law() has filled in the defaults).
using ParameterValues = std::map<std::string, double>;

struct Entry {
  std::string name;
  std::string reference;
  std::string forces;
  bool needs_material = false;   // the law is written with mu, rho_g (and rho_p)
  std::vector<ParameterSpec> parameters;
  // ctx.projectile and ctx.gravity_mps2 are valid; ctx.material is set when needs_material.
  std::unique_ptr<DragLaw> (*build)(const ParameterValues&, const LawContext&);
  // Inputs of the projectile beyond its mass and diameter that the law's forces draw on.
  bool uses_area = false;                 // the cross-section A
  bool uses_projectile_density = false;   // rho_p
};

// In the order of the paper's Table 1.
const std::vector<Entry>& entries();

}  // namespace regolith::model::table1
