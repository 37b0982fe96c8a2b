#include "regolith/cli/caveats_output.h"

namespace regolith::cli {
namespace {

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

}  // namespace

void put_caveats(nlohmann::ordered_json& j, const util::Caveats& c, bool with_warnings) {
  j["flags"] = c.flag_names();
  j["messages"] = c.messages();
  if (with_warnings) j["warnings"] = c.warnings;
}

std::string flags_cell(const util::Caveats& c) {
  return c.flags().empty() ? "none" : c.joined_flags(";");
}

std::string messages_cell(const util::Caveats& c) { return joined(c.messages(), "; "); }

std::string warnings_cell(const util::Caveats& c) { return joined(c.warnings, "; "); }

std::string caveat_notes(const util::Caveats& c) {
  std::string s;
  for (const auto& m : c.messages()) s += "note: " + m + "\n";
  for (const auto& w : c.warnings) s += "warning: " + w + "\n";
  return s;
}

std::vector<std::string> caveat_label_lines(const util::Caveats& c, std::size_t max_lines) {
  std::vector<std::string> lines;
  if (!c.flags().empty()) lines.push_back("flags: " + c.joined_flags(", "));
  for (const auto& w : c.warnings) lines.push_back("warning: " + w);
  if (max_lines > 0 && lines.size() > max_lines) {
    const std::size_t rest = lines.size() - max_lines + 1;
    lines.resize(max_lines);
    lines.back() = std::to_string(rest) + " more caveats: see the text output";
  }
  return lines;
}

}  // namespace regolith::cli
