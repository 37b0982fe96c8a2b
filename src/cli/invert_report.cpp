#include "regolith/cli/invert_report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

#include "regolith/cli/gnuplot.h"

namespace regolith::cli {

using Json = nlohmann::ordered_json;
using inversion::FreeSet;
using inversion::SitePosterior;

namespace {

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::string dashed(std::string s) {
  std::replace(s.begin(), s.end(), '_', '-');
  return s;
}

}  // namespace

inversion::ParameterSummary parameter_summary(const inversion::Posterior& p,
                                              const inversion::Prior& prior) {
  inversion::ParameterSummary ps;
  ps.name = p.target == inversion::Target::friction_angle ? "friction_angle" : "bulk_density";
  ps.unit = inversion::target_unit(p.target);
  ps.median = p.median;
  ps.map = p.map;
  ps.ci68_lo = p.ci68_lo;
  ps.ci68_hi = p.ci68_hi;
  ps.ci95_lo = p.ci95_lo;
  ps.ci95_hi = p.ci95_hi;
  ps.prior = prior;
  return ps;
}

SitePosterior from_single_impact(const inversion::Problem& p, const inversion::Posterior& post) {
  SitePosterior s;
  const bool phi = p.target == inversion::Target::friction_angle;
  s.solve_for = phi ? FreeSet::friction_angle : FreeSet::bulk_density;
  s.method = post.method;
  s.nuisance = post.nuisance;
  s.parameters.push_back(parameter_summary(post, p.prior));
  s.flags = post.flags;
  s.messages = post.messages;
  s.min_chi2 = post.min_chi2;
  s.chi2_dof = post.min_chi2 ? 1 : 0;
  s.evaluations = post.evaluations;
  s.reachable_depth_lo_m = post.reachable_depth_lo_m;
  s.reachable_depth_hi_m = post.reachable_depth_hi_m;
  s.curve = inversion::posterior_curve(p, post, 401);
  return s;
}

void print_posterior(const SitePosterior& post, Format fmt, std::ostream& out) {
  const bool two = post.parameters.size() == 2;
  const std::string flags = joined(post.flags, ";");
  switch (fmt) {
    case Format::json: {
      Json j;
      j["solve_for"] = inversion::free_set_name(post.solve_for);
      for (const auto& ps : post.parameters) {
        const std::string pre = two ? ps.name + "_" : "";
        if (!two) j["unit"] = ps.unit;
        else j[pre + "unit"] = ps.unit;
        j[pre + "median"] = ps.median;
        j[pre + "map"] = ps.map;
        j[pre + "ci68"] = {ps.ci68_lo, ps.ci68_hi};
        j[pre + "ci95"] = {ps.ci95_lo, ps.ci95_hi};
        j[pre + "prior"] = {ps.prior.lo, ps.prior.hi};
      }
      j["method"] = post.method;
      j["nuisance"] = post.nuisance;
      j["flags"] = post.flags;
      j["messages"] = post.messages;
      if (post.reachable_depth_lo_m)
        j["reachable_depth"] = {number_or_null(*post.reachable_depth_lo_m),
                                number_or_null(*post.reachable_depth_hi_m)};
      j["min_chi2"] = post.min_chi2 ? Json(*post.min_chi2) : Json(nullptr);
      j["chi2_dof"] = post.chi2_dof;
      for (const auto& [k, v] : post.diagnostics) j[k] = number_or_null(v);
      j["evaluations"] = post.evaluations;
      out << j.dump(2) << '\n';
      break;
    }
    case Format::csv: {
      std::string head = "solve_for", row = inversion::free_set_name(post.solve_for);
      for (const auto& ps : post.parameters) {
        const std::string pre = two ? ps.name + "_" : "";
        head += "," + pre + "unit";
        row += "," + csv_field(ps.unit);
        for (const char* k : {"median", "map", "ci68_lo", "ci68_hi", "ci95_lo", "ci95_hi"})
          head += "," + pre + k;
        for (double x : {ps.median, ps.map, ps.ci68_lo, ps.ci68_hi, ps.ci95_lo, ps.ci95_hi}) {
          row += ',';
          append_exact_number(row, x);
        }
      }
      head += ",method,nuisance,flags";
      row += "," + post.method + "," + csv_field(post.nuisance) + "," + csv_field(flags);
      out << head << '\n' << row << '\n';
      break;
    }
    case Format::table:
    case Format::markdown: {
      auto m = [](double x) { return rounded_number(x, 5); };
      std::ostringstream os;
      std::string what;
      for (const auto& ps : post.parameters)
        what += (what.empty() ? "" : " and ") + dashed(ps.name) + " [" + ps.unit + "]";
      os << "Inversion for " << what << ": method " << post.method
         << ", nuisance: " << post.nuisance << ", uniform prior";
      for (const auto& ps : post.parameters)
        os << " " << m(ps.prior.lo) << ":" << m(ps.prior.hi) << " " << ps.unit;
      os << "\n";
      std::vector<std::vector<std::string>> rows;
      for (const auto& ps : post.parameters) {
        const std::string pre = two ? dashed(ps.name) + " " : "";
        const std::string u = " " + ps.unit;
        rows.push_back({pre + "median", m(ps.median) + u});
        rows.push_back({pre + (two ? "MAP (joint)" : "MAP"), m(ps.map) + u});
        rows.push_back({pre + "68 % interval", "[" + m(ps.ci68_lo) + ", " + m(ps.ci68_hi) + "]" + u});
        rows.push_back({pre + "95 % interval", "[" + m(ps.ci95_lo) + ", " + m(ps.ci95_hi) + "]" + u});
      }
      rows.push_back({"flags", flags.empty() ? "none" : flags});
      if (post.min_chi2)
        rows.push_back({"min chi^2 (" + std::to_string(post.chi2_dof) + " dof)", m(*post.min_chi2)});
      // A diagnostic the method could not define (e.g. R-hat of a chain that never moved) is
      // shown as such, as JSON shows it null.
      for (const auto& [k, v] : post.diagnostics)
        rows.push_back({k, std::isnan(v) ? std::string("undefined") : m(v)});
      os << render_table({"quantity", "value"}, rows, fmt == Format::markdown);
      for (const auto& msg : post.messages) os << "note: " << msg << "\n";
      out << os.str();
      break;
    }
  }
}

std::string posterior_csv(const SitePosterior& post) {
  std::string s = "# regolith posterior v1\n# solve_for = ";
  s += inversion::free_set_name(post.solve_for);
  s += "\n# method = " + post.method + "; nuisance: " + post.nuisance + "\n";
  if (post.parameters.size() == 1) {
    const auto& ps = post.parameters[0];
    s += "# unit = " + ps.unit + "\n# density in 1/" + ps.unit +
         " over the support of the posterior; zero outside\n";
    s += ps.name + ",density,cdf\n";
    for (const auto& x : post.curve) append_csv_row(s, {x.x, x.density, x.cdf});
  } else {
    s += "# units = deg, kg/m^3; density in 1/(deg kg/m^3) on a Gauss-Legendre tensor grid over "
         "the box holding the posterior; zero outside\n";
    s += "friction_angle,bulk_density,density\n";
    const std::size_t ny = post.y_nodes.size();
    for (std::size_t i = 0; i < post.x_nodes.size(); ++i)
      for (std::size_t j = 0; j < ny; ++j)
        append_csv_row(s, {post.x_nodes[i], post.y_nodes[j], post.density[i * ny + j]});
  }
  return s;
}

namespace {

// Density levels enclosing 68 % and 95 % of the mass (highest-density regions) of a density on
// nodes with per-node cell areas.
std::pair<double, double> hpd_levels(const std::vector<double>& dens,
                                     const std::vector<double>& area) {
  std::vector<std::pair<double, double>> v;
  double total = 0.0;
  for (std::size_t i = 0; i < dens.size(); ++i) {
    v.emplace_back(dens[i], dens[i] * area[i]);
    total += dens[i] * area[i];
  }
  std::sort(v.begin(), v.end(), [](auto& a, auto& b) { return a.first > b.first; });
  double acc = 0.0, l68 = 0.0, l95 = 0.0;
  for (const auto& [d, mass] : v) {
    acc += mass;
    if (l68 == 0.0 && acc >= 0.68 * total) l68 = d;
    if (l95 == 0.0 && acc >= 0.95 * total) l95 = d;
  }
  return {l68, l95};
}

std::vector<double> spacing(const std::vector<double>& x) {
  std::vector<double> w(x.size(), 1.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double a = i > 0 ? x[i - 1] : x[i], b = i + 1 < x.size() ? x[i + 1] : x[i];
    w[i] = std::max(0.5 * (b - a), 1e-300);
  }
  return w;
}

}  // namespace

void plot_posterior(const SitePosterior& post, const std::string& path, const std::string& field) {
  auto num = [](double v) { return exact_number(v); };
  if (post.parameters.size() == 1) {
    const auto& ps = post.parameters[0];
    std::string rows;
    for (const auto& x : post.curve)
      if (std::isfinite(x.density)) rows += num(x.x) + " " + num(x.density) + "\n";
    if (rows.empty()) rows = num(ps.median) + " 0\n";
    std::ostringstream sc;
    sc << "set xlabel '" << dashed(ps.name) << " [" << ps.unit << "]'\n"
       << "set ylabel 'posterior density [1/" << ps.unit << "]'\n"
       << "set title 'regolith invert: " << post.method << ", median " << rounded_number(ps.median, 5)
       << " " << ps.unit << "'\nset key top right\nset grid\n"
       << "set style fill transparent solid 0.25 noborder\n"
       << "set arrow from " << num(ps.median) << ", graph 0 to " << num(ps.median)
       << ", graph 1 nohead lc rgb 'black' dt 2\n"
       << "plot $density using 1:(($1 >= " << num(ps.ci95_lo) << " && $1 <= " << num(ps.ci95_hi)
       << ") ? $2 : 1/0) with filledcurves y1=0 lc rgb '#6baed6' title '95 %', \\\n"
       << "     $density using 1:(($1 >= " << num(ps.ci68_lo) << " && $1 <= " << num(ps.ci68_hi)
       << ") ? $2 : 1/0) with filledcurves y1=0 lc rgb '#2171b5' title '68 %', \\\n"
       << "     $density using 1:2 with lines lw 2 lc rgb 'black' title 'posterior'\n";
    render_png(path, field, 800, 500, {{"density", rows}}, sc.str());
    return;
  }
  // 2-D: density map with HPD contours, marginals above and to the right.
  const std::size_t nx = post.x_nodes.size(), ny = post.y_nodes.size();
  const auto wx = spacing(post.x_nodes), wy = spacing(post.y_nodes);
  std::vector<double> area(nx * ny);
  for (std::size_t i = 0; i < nx; ++i)
    for (std::size_t j = 0; j < ny; ++j) area[i * ny + j] = wx[i] * wy[j];
  const auto [l68, l95] = hpd_levels(post.density, area);
  std::string grid;
  for (std::size_t i = 0; i < nx; ++i) {
    for (std::size_t j = 0; j < ny; ++j)
      grid += num(post.x_nodes[i]) + " " + num(post.y_nodes[j]) + " " +
              num(post.density[i * ny + j]) + "\n";
    grid += "\n";
  }
  std::string mx, my;
  for (const auto& s : post.marginals[0]) mx += num(s.x) + " " + num(s.density) + "\n";
  for (const auto& s : post.marginals[1]) my += num(s.x) + " " + num(s.density) + "\n";
  std::ostringstream sc;
  sc << "set multiplot\n"
     // Contour lines computed into a table first, then drawn over the map.
     << "set contour base\nunset surface\nset view map\nset cntrparam levels discrete "
     << num(l95) << "," << num(l68) << "\nset table $contours\nsplot $grid using 1:2:3 with lines\n"
     << "unset table\nunset contour\nset surface\n"
     << "set size 0.72,0.72\nset origin 0.0,0.0\nset lmargin at screen 0.1\nset rmargin at screen 0.72\n"
     << "set bmargin at screen 0.1\nset tmargin at screen 0.72\n"
     << "set xlabel 'friction angle [deg]'\nset ylabel 'bulk density [kg/m^3]'\n"
     << "set xrange [" << num(post.x_nodes.front()) << ":" << num(post.x_nodes.back()) << "]\n"
     << "set yrange [" << num(post.y_nodes.front()) << ":" << num(post.y_nodes.back()) << "]\n"
     << "unset colorbox\nset palette defined (0 'white', 1 '#6baed6', 2 '#08306b')\n"
     << "set key bottom left\n"
     << "plot $grid using 1:2:3 with image notitle, $contours using 1:2 with lines lw 2 "
        "lc rgb 'black' title '68 % and 95 % HPD'\n"
     << "unset key\nset lmargin at screen 0.1\nset rmargin at screen 0.72\n"
     << "set bmargin at screen 0.74\nset tmargin at screen 0.95\nset format x ''\nunset xlabel\n"
     << "set ylabel 'density'\nset autoscale y\nset title 'regolith invert: " << post.method
     << ", both (joint posterior and marginals)'\n"
     << "plot $mx using 1:2 with lines lw 2 lc rgb '#08306b'\n"
     << "unset title\nset format x '%g'\nset lmargin at screen 0.74\nset rmargin at screen 0.95\n"
     << "set bmargin at screen 0.1\nset tmargin at screen 0.72\nset format y ''\nunset ylabel\n"
     << "set xlabel 'density'\nset autoscale x\nunset xtics\n"
     << "set yrange [" << num(post.y_nodes.front()) << ":" << num(post.y_nodes.back()) << "]\n"
     << "plot $my using 2:1 with lines lw 2 lc rgb '#08306b'\nunset multiplot\n";
  render_png(path, field, 800, 800, {{"grid", grid}, {"mx", mx}, {"my", my}}, sc.str());
}

std::vector<std::string> batch_result_columns(FreeSet f) {
  std::vector<std::string> base{"median", "map", "ci68_lo", "ci68_hi", "ci95_lo", "ci95_hi"};
  std::vector<std::string> out;
  if (f == FreeSet::both) {
    for (const char* p : {"friction_angle_", "bulk_density_"})
      for (const auto& k : base) out.push_back(p + k);
  } else {
    out = base;
  }
  out.push_back("method");
  out.push_back("flags");
  return out;
}

void append_batch_result(std::string& row, const SitePosterior& post) {
  for (const auto& ps : post.parameters)
    for (double x : {ps.median, ps.map, ps.ci68_lo, ps.ci68_hi, ps.ci95_lo, ps.ci95_hi}) {
      row += ',';
      append_exact_number(row, x);
    }
  row += "," + post.method + ",";
  append_csv_field(row, joined(post.flags, ";"));
}

}  // namespace regolith::cli
