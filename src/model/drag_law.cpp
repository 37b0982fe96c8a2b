#include "regolith/model/drag_law.h"

#include <stdexcept>

namespace regolith::model {

const std::vector<LawInfo>& law_catalogue() {
  static const std::vector<LawInfo> laws;
  return laws;
}

const LawInfo* find_law(const std::string& name) {
  for (const auto& l : law_catalogue())
    if (l.name == name) return &l;
  return nullptr;
}

std::unique_ptr<DragLaw> make_law(const std::string& name, const std::map<std::string, double>&,
                                  const LawContext&) {
  throw std::invalid_argument("law = " + name + " is unknown");
}

}  // namespace regolith::model
