#include "regolith/util/caveats.h"

#include <algorithm>
#include <array>

namespace regolith::util {
namespace {

// In the enum's order; the test checks that every flag has a distinct name that reads back.
constexpr std::array<std::string_view, 19> kNames = {
    "unconstrained",
    "at_prior_bound",
    "no_arrest_region",
    "observation_outside_model_range",
    "observations_inconsistent",
    "nuisance_search_capped",
    "degenerate",
    "chain_too_short",
    "rank_deficient",
    "gaussian_band_unreliable",
    "beyond_tested_froude",
    "speed_inconsistent",
    "rebound",
    "truncated",
    "clipped",
    "oblique",
    "beyond_10_diameters",
    "shallow_for_diameter",
    "unmeasured",
};
static_assert(kNames.size() == static_cast<std::size_t>(Flag::unmeasured) + 1,
              "one name per flag");

bool is_message_of(const std::string& line, Flag f) {
  const std::string_view n = flag_name(f);
  return line.size() > n.size() && line.compare(0, n.size(), n) == 0 && line[n.size()] == ':';
}

}  // namespace

std::string_view flag_name(Flag f) { return kNames[static_cast<std::size_t>(f)]; }

std::optional<Flag> flag_named(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (kNames[i] == name) return static_cast<Flag>(i);
  return std::nullopt;
}

void Caveats::raise(Flag f, const std::string& message) {
  if (!has(f)) flags_.push_back(f);
  if (!message.empty()) messages_.push_back(std::string(flag_name(f)) + ": " + message);
}

void Caveats::lower(Flag f) {
  flags_.erase(std::remove(flags_.begin(), flags_.end(), f), flags_.end());
  messages_.erase(std::remove_if(messages_.begin(), messages_.end(),
                                 [f](const std::string& m) { return is_message_of(m, f); }),
                  messages_.end());
}

bool Caveats::has(Flag f) const { return std::find(flags_.begin(), flags_.end(), f) != flags_.end(); }

std::vector<std::string> Caveats::flag_names() const {
  std::vector<std::string> out;
  out.reserve(flags_.size());
  for (Flag f : flags_) out.emplace_back(flag_name(f));
  return out;
}

std::string Caveats::joined_flags(std::string_view separator) const {
  std::string out;
  for (Flag f : flags_) {
    if (!out.empty()) out += separator;
    out += flag_name(f);
  }
  return out;
}

void Caveats::merge(const Caveats& other) {
  for (Flag f : other.flags_)
    if (!has(f)) flags_.push_back(f);
  messages_.insert(messages_.end(), other.messages_.begin(), other.messages_.end());
  warnings.insert(warnings.end(), other.warnings.begin(), other.warnings.end());
}

}  // namespace regolith::util
