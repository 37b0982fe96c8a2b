#include "regolith/cli/posterior_output.h"

#include <cmath>
#include <ostream>
#include <sstream>

namespace regolith::cli {

using Json = nlohmann::ordered_json;

namespace {

std::string unit_of(inversion::Target t) {
  return t == inversion::Target::friction_angle ? "deg" : "kg/m^3";
}

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string joined_flags(const inversion::Posterior& post) {
  std::string s;
  for (std::size_t i = 0; i < post.flags.size(); ++i) s += (i ? ";" : "") + post.flags[i];
  return s;
}

}  // namespace

Json posterior_json(const inversion::Problem& p, const inversion::Posterior& post) {
  Json j;
  j["solve_for"] = inversion::target_name(post.target);
  j["unit"] = unit_of(post.target);
  j["median"] = post.median;
  j["map"] = post.map;
  j["ci68"] = {post.ci68_lo, post.ci68_hi};
  j["ci95"] = {post.ci95_lo, post.ci95_hi};
  j["method"] = post.method;
  j["nuisance"] = post.nuisance;
  j["flags"] = post.flags;
  j["messages"] = post.messages;
  j["prior"] = {p.prior.lo, p.prior.hi};
  j["reachable_depth"] = {number_or_null(post.reachable_depth_lo_m),
                          number_or_null(post.reachable_depth_hi_m)};
  j["min_chi2"] = post.min_chi2 ? Json(*post.min_chi2) : Json(nullptr);
  j["evaluations"] = post.evaluations;
  return j;
}

std::vector<std::pair<std::string, std::string>> posterior_csv_cells(const inversion::Posterior& post) {
  std::vector<std::pair<std::string, std::string>> c{
      {"solve_for", inversion::target_name(post.target)}, {"unit", csv_field(unit_of(post.target))}};
  const char* names[] = {"median", "map", "ci68_lo", "ci68_hi", "ci95_lo", "ci95_hi"};
  const double values[] = {post.median, post.map, post.ci68_lo, post.ci68_hi, post.ci95_lo, post.ci95_hi};
  for (int i = 0; i < 6; ++i) c.emplace_back(names[i], exact_number(values[i]));
  c.emplace_back("method", post.method);
  c.emplace_back("nuisance", csv_field(post.nuisance));
  c.emplace_back("flags", csv_field(joined_flags(post)));
  return c;
}

void write_posterior(const inversion::Problem& p, const inversion::Posterior& post, Format fmt,
                     std::ostream& out) {
  const std::string free = inversion::target_name(post.target);
  const std::string unit = unit_of(post.target);
  switch (fmt) {
    case Format::json:
      out << posterior_json(p, post).dump(2) << '\n';
      break;
    case Format::csv: {
      std::string head, row;
      for (const auto& [k, v] : posterior_csv_cells(post)) {
        head += (head.empty() ? "" : ",") + k;
        row += (row.empty() ? "" : ",") + v;
      }
      out << head << '\n' << row << '\n';
      break;
    }
    case Format::table:
    case Format::markdown: {
      auto m = [](double x) { return rounded_number(x, 5); };
      const std::string flags = joined_flags(post);
      std::ostringstream os;
      os << "Inversion for " << free << " [" << unit << "]: method grid, nuisance: "
         << post.nuisance << ", uniform prior " << m(p.prior.lo) << ":" << m(p.prior.hi) << " "
         << unit << "\n";
      std::vector<std::vector<std::string>> rows{
          {"median", m(post.median) + " " + unit},
          {"MAP", m(post.map) + " " + unit},
          {"68 % interval", "[" + m(post.ci68_lo) + ", " + m(post.ci68_hi) + "] " + unit},
          {"95 % interval", "[" + m(post.ci95_lo) + ", " + m(post.ci95_hi) + "] " + unit},
          {"flags", flags.empty() ? "none" : flags}};
      if (post.min_chi2) rows.push_back({"min chi^2 (depth + duration)", m(*post.min_chi2)});
      os << render_table({"quantity", "value"}, rows, fmt == Format::markdown);
      for (const auto& msg : post.messages) os << "note: " << msg << "\n";
      out << os.str();
      break;
    }
  }
}

}  // namespace regolith::cli
