#include "regolith/cli/invert_report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

#include "regolith/cli/caveats_output.h"
#include "regolith/cli/gnuplot.h"
#include "regolith/inversion/quantiles.h"
#include "regolith/model/eq12_closed_form.h"
#include "regolith/model/prediction.h"

namespace regolith::cli {

using Json = nlohmann::ordered_json;
using inversion::FreeSet;
using inversion::SitePosterior;

namespace {

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }


std::string dashed(std::string s) {
  std::replace(s.begin(), s.end(), '_', '-');
  return s;
}

}  // namespace

namespace {

std::string density_text(const ImpactInputs& in) {
  return rounded_number(in.projectile_density_kgpm3, 5) + " kg/m^3" +
         (in.density_from_sphere ? " (derived: m / sphere volume)" : "");
}

std::string diameter_text(const ImpactInputs& in) {
  return rounded_number(in.diameter_m, 5) + " m" +
         (in.diameter_from_area ? " (derived: D' = 2 sqrt(A/pi))" : "");
}

// The derived inputs of a report, one field over its impacts (`;`-joined for a site).
template <class F>
std::string over_impacts(const InvertReport& r, F&& f) {
  std::string s;
  for (std::size_t i = 0; i < r.inputs.size(); ++i) s += (i ? ";" : "") + f(r.inputs[i]);
  return s;
}

const std::vector<std::string>& derived_columns() {
  static const std::vector<std::string> c{"diameter_used",      "diameter_source",
                                          "projectile_density_used", "projectile_density_source",
                                          "froude",             "regime",
                                          "warnings"};
  return c;
}

void append_derived(std::string& row, const InvertReport& r) {
  auto exact = [](double v) { return exact_number(v); };
  row += ',' + over_impacts(r, [&](const ImpactInputs& in) { return exact(in.diameter_m); });
  row += ',' + over_impacts(r, [](const ImpactInputs& in) {
    return std::string(in.diameter_from_area ? "area" : "given");
  });
  row += ',' + over_impacts(r, [&](const ImpactInputs& in) {
    return exact(in.projectile_density_kgpm3);
  });
  row += ',' + over_impacts(r, [](const ImpactInputs& in) {
    return std::string(in.density_from_sphere ? "sphere" : "given");
  });
  row += ',' + over_impacts(r, [&](const ImpactInputs& in) { return exact(in.froude); });
  row += ',' + over_impacts(r, [](const ImpactInputs& in) { return in.regime; });
  row += ',';
  append_csv_field(row, warnings_cell(r.post.caveats));
}

}  // namespace

InvertReport make_report(const inversion::SiteProblem& site,
                         const std::vector<bool>& diameter_from_area, SitePosterior post) {
  InvertReport r;
  // The material at the posterior median (the known property at its value).
  double phi_deg = site.friction_angle_deg.value, rho_g = site.bulk_density_kgpm3.value;
  for (const auto& ps : post.parameters) {
    if (ps.name == "friction_angle") phi_deg = ps.median;
    if (ps.name == "bulk_density") rho_g = ps.median;
  }
  model::Material mat;
  mat.friction_angle_rad = phi_deg * 3.14159265358979323846 / 180.0;
  mat.bulk_density_kgpm3 = rho_g;
  const double g = site.gravity_mps2.value;
  const bool several = site.impacts.size() > 1 || site.impacts.at(0).label.rfind("line", 0) == 0;
  for (std::size_t i = 0; i < site.impacts.size(); ++i) {
    const inversion::Impact& im = site.impacts[i];
    model::Projectile proj;
    proj.mass_kg = im.mass_kg.value;
    proj.diameter_m = im.diameter_m.value;
    proj.area_m2 = im.area_m2;
    proj.density_kgpm3 = im.projectile_density_kgpm3;
    ImpactInputs in;
    in.label = im.label;
    in.diameter_m = proj.diameter_m;
    in.diameter_from_area = i < diameter_from_area.size() && diameter_from_area[i];
    in.projectile_density_kgpm3 = proj.density();
    in.density_from_sphere = !im.projectile_density_kgpm3;
    in.froude = model::froude_number(im.velocity_mps.value, g, proj.diameter_m);
    const model::ScaledDrag d =
        model::scaled(model::physical_drag(proj, mat, g, site.constants.value));
    in.regime = model::regime_name(model::regime_of(d, in.froude));
    const std::string pre = several ? im.label + ": " : "";
    for (const auto& w : model::calibration_warnings(proj, mat, in.froude))
      post.caveats.warnings.push_back(pre + w);
    if (im.area_m2 && in.density_from_sphere)
      post.caveats.warnings.push_back(pre + "an area is given but the projectile density is a sphere's, m / (pi D^3 / 6) = " +
                           rounded_number(in.projectile_density_kgpm3, 4) +
                           " kg/m^3: a lander or a pad is not a sphere: give --projectile-density (column projectile_density)");
    r.inputs.push_back(in);
  }
  r.post = std::move(post);
  return r;
}

Json report_json(const InvertReport& r) {
  const SitePosterior& post = r.post;
  const bool two = post.parameters.size() == 2;
  Json j;
  j["solve_for"] = inversion::free_set_name(post.solve_for);
  for (const auto& ps : post.parameters) {
    const std::string pre = two ? ps.name + "_" : "";
    if (!two) j["unit"] = ps.unit;
    else j[pre + "unit"] = ps.unit;
    j[pre + "median"] = number_or_null(ps.median);
    j[pre + "map"] = number_or_null(ps.map);
    j[pre + "ci68"] = {number_or_null(ps.ci68_lo), number_or_null(ps.ci68_hi)};
    j[pre + "ci95"] = {number_or_null(ps.ci95_lo), number_or_null(ps.ci95_hi)};
    j[pre + "prior"] = {ps.prior.lo, ps.prior.hi};
  }
  j["method"] = post.method;
  j["nuisance"] = post.nuisance;
  // A bare posterior has no derived inputs and no warnings key.
  put_caveats(j, post.caveats, /*with_warnings=*/!r.inputs.empty());
  if (!r.inputs.empty()) {
    Json d = Json::array();
    for (const auto& in : r.inputs)
      d.push_back({{"impact", in.label},
                   {"diameter", in.diameter_m},
                   {"diameter_source", in.diameter_from_area ? "area" : "given"},
                   {"projectile_density", in.projectile_density_kgpm3},
                   {"projectile_density_source", in.density_from_sphere ? "sphere" : "given"},
                   {"froude", in.froude},
                   {"regime", in.regime}});
    j["derived_inputs"] = d;
  }
  if (post.reachable_depth_lo_m)
    j["reachable_depth"] = {number_or_null(*post.reachable_depth_lo_m),
                            number_or_null(*post.reachable_depth_hi_m)};
  j["min_chi2"] = post.min_chi2 ? number_or_null(*post.min_chi2) : Json(nullptr);
  j["chi2_dof"] = post.chi2_dof;
  for (const auto& dg : post.diagnostics) {
    // Counts (walkers, steps) are integers in JSON, as they are in the options.
    if (dg.count && std::isfinite(dg.value)) j[dg.name] = static_cast<long long>(dg.value);
    else j[dg.name] = number_or_null(dg.value);
  }
  j["evaluations"] = post.evaluations;
  return j;
}

void print_report(const InvertReport& r, Format fmt, std::ostream& out) {
  const SitePosterior& post = r.post;
  const bool two = post.parameters.size() == 2;
  const std::string flags = post.caveats.joined_flags(";");
  switch (fmt) {
    case Format::json: {
      // Text a user passed in (labels) may hold invalid UTF-8: replaced by U+FFFD, so that the
      // output is always valid JSON.
      out << report_json(r).dump(2, ' ', false, Json::error_handler_t::replace) << '\n';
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
      if (!r.inputs.empty()) {
        for (const auto& c : derived_columns()) head += "," + c;
        append_derived(row, r);
      }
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
      rows.push_back({"flags", flags_cell(post.caveats)});
      if (post.min_chi2)
        rows.push_back({"min chi^2 (" + std::to_string(post.chi2_dof) + " dof)", m(*post.min_chi2)});
      // A diagnostic the method could not define (e.g. R-hat of a chain that never moved) is
      // shown as such, as JSON shows it null.
      for (const auto& dg : post.diagnostics)
        rows.push_back({dg.name, std::isnan(dg.value) ? std::string("undefined")
                                 : dg.count ? std::to_string(static_cast<long long>(dg.value))
                                            : m(dg.value)});
      const bool several = r.inputs.size() > 1;
      for (const auto& in : r.inputs) {
        const std::string pre = several ? in.label + " " : "";
        rows.push_back({pre + "diameter", diameter_text(in)});
        rows.push_back({pre + "projectile density", density_text(in)});
        rows.push_back({pre + "Fr", m(in.froude)});
        rows.push_back({pre + "regime (at the median)", in.regime});
      }
      os << render_table({"quantity", "value"}, rows, fmt == Format::markdown);
      os << caveat_notes(post.caveats);
      out << os.str();
      break;
    }
  }
}

void print_posterior(const SitePosterior& post, Format fmt, std::ostream& out) {
  InvertReport r;
  r.post = post;
  print_report(r, fmt, out);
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

namespace {

// A gnuplot single-quoted string: a quote inside is doubled.
std::string quoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) {
    q += c;
    if (c == '\'') q += '\'';
  }
  return q + "'";
}

// The caveats printed under a figure: flags, then warnings, one label line each (at most 6, the
// rest counted), in red and without enhanced-text markup (a '^' or '_' stays as written).
std::string caveat_labels(const InvertReport& r, double bottom_screen) {
  const std::vector<std::string> lines = caveat_label_lines(r.post.caveats, 6);
  std::ostringstream sc;
  for (std::size_t i = 0; i < lines.size(); ++i)
    sc << "set label " << 100 + i << " " << quoted(lines[i]) << " at screen 0.01, screen "
       << bottom_screen - 0.025 * static_cast<double>(i)
       << " left front noenhanced font ',8' tc rgb '#b00000'\n";
  return sc.str();
}

std::size_t caveat_count(const InvertReport& r) { return caveat_label_lines(r.post.caveats, 6).size(); }

}  // namespace

FigureScript figure_script(const InvertReport& r) {
  FigureScript fig;
  const SitePosterior& post = r.post;
  auto num = [](double v) { return exact_number(v); };
  const std::size_t caveats = caveat_count(r);
  // Room under the plot for the caveat lines (screen fraction).
  const double caveat_room = caveats ? 0.03 + 0.025 * static_cast<double>(caveats) : 0.0;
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
       << ", graph 1 nohead lc rgb 'black' dt 2\n";
    if (caveats) sc << "set bmargin at screen " << 0.1 + caveat_room << "\n" << caveat_labels(r, caveat_room);
    // A posterior against a prior bound: the bound drawn, so that the cut is visible.
    if (post.caveats.has(util::Flag::at_prior_bound)) {
      const double b = std::abs(ps.median - ps.prior.lo) < std::abs(ps.prior.hi - ps.median)
                           ? ps.prior.lo
                           : ps.prior.hi;
      sc << "set arrow from " << num(b) << ", graph 0 to " << num(b)
         << ", graph 1 nohead front lc rgb '#b00000' lw 2\n"
         << "set label " << quoted("prior bound") << " at " << num(b)
         << ", graph 0.5 rotate by 90 offset -1,0 center front tc rgb '#b00000'\n";
    }
    sc << "plot $density using 1:(($1 >= " << num(ps.ci95_lo) << " && $1 <= " << num(ps.ci95_hi)
       << ") ? $2 : 1/0) with filledcurves y1=0 lc rgb '#6baed6' title '95 %', \\\n"
       << "     $density using 1:(($1 >= " << num(ps.ci68_lo) << " && $1 <= " << num(ps.ci68_hi)
       << ") ? $2 : 1/0) with filledcurves y1=0 lc rgb '#2171b5' title '68 %', \\\n"
       << "     $density using 1:2 with lines lw 2 lc rgb 'black' title 'posterior'\n";
    fig.width_px = 800;
    fig.height_px = 500 + static_cast<int>(25 * caveats);
    fig.blocks = {{"density", rows}};
    fig.script = sc.str();
    return fig;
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
  const std::string ux = post.parameters[0].unit, uy = post.parameters[1].unit;
  // Panels stacked above the caveat lines: the map's bottom edge moves up by their room.
  const double b0 = 0.1 + caveat_room, top = 0.72, split = 0.74;
  std::ostringstream sc;
  sc << "set multiplot\n";
  if (caveats) sc << caveat_labels(r, caveat_room);
  // Each credible contour computed into its own table, so that each gets its own style and key.
  sc << "set contour base\nunset surface\nset view map\n";
  for (const auto& [name, level] : {std::pair<const char*, double>{"c95", l95}, {"c68", l68}})
    sc << "set cntrparam levels discrete " << num(level) << "\nset table $" << name
       << "\nsplot $grid using 1:2:3 with lines\nunset table\n";
  sc << "unset contour\nset surface\n"
     << "set lmargin at screen 0.1\nset rmargin at screen 0.72\n"
     << "set bmargin at screen " << b0 << "\nset tmargin at screen " << top << "\n"
     << "set xlabel 'friction angle [" << ux << "]'\nset ylabel 'bulk density [" << uy << "]'\n"
     << "set xrange [" << num(post.x_nodes.front()) << ":" << num(post.x_nodes.back()) << "]\n"
     << "set yrange [" << num(post.y_nodes.front()) << ":" << num(post.y_nodes.back()) << "]\n"
     << "unset colorbox\nset palette defined (0 'white', 1 '#6baed6', 2 '#08306b')\n"
     << "set key bottom left box opaque\n"
     << "plot $grid using 1:2:3 with image notitle, \\\n"
     << "     $c68 using 1:2 with lines lw 2.5 lc rgb 'black' dt 1 title '68 % HPD', \\\n"
     << "     $c95 using 1:2 with lines lw 2 lc rgb '#d95f02' dt 2 title '95 % HPD'\n"
     << "unset key\nunset label\nset lmargin at screen 0.1\nset rmargin at screen 0.72\n"
     << "set bmargin at screen " << split << "\nset tmargin at screen 0.95\nset format x ''\nunset xlabel\n"
     << "set ylabel 'density [1/" << ux << "]'\nset autoscale y\nset title 'regolith invert: "
     << post.method << ", both (joint posterior and marginals)'\n"
     << "plot $mx using 1:2 with lines lw 2 lc rgb '#08306b'\n"
     << "unset title\nset format x '%g'\nset lmargin at screen " << split
     << "\nset rmargin at screen 0.95\n"
     << "set bmargin at screen " << b0 << "\nset tmargin at screen " << top
     << "\nset format y ''\nunset ylabel\n"
     << "set xlabel 'density [1/(" << uy << ")]'\nset autoscale x\nset xtics rotate by -45 font ',7'\n"
     << "set yrange [" << num(post.y_nodes.front()) << ":" << num(post.y_nodes.back()) << "]\n"
     << "plot $my using 2:1 with lines lw 2 lc rgb '#08306b'\nunset multiplot\n";
  fig.width_px = 800;
  fig.height_px = 800 + static_cast<int>(25 * caveats);
  fig.blocks = {{"grid", grid}, {"mx", mx}, {"my", my}};
  fig.script = sc.str();
  return fig;
}

void plot_report(util::OutputTransaction& outputs, const InvertReport& r, const std::string& path,
                 const std::string& field) {
  const FigureScript fig = figure_script(r);
  render_png(outputs, path, field, fig.width_px, fig.height_px, fig.blocks, fig.script);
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
  for (const auto& c : derived_columns()) out.push_back(c);
  return out;
}

void append_batch_result(std::string& row, const InvertReport& r) {
  for (const auto& ps : r.post.parameters)
    for (double x : {ps.median, ps.map, ps.ci68_lo, ps.ci68_hi, ps.ci95_lo, ps.ci95_hi}) {
      row += ',';
      append_exact_number(row, x);
    }
  row += "," + r.post.method + ",";
  append_csv_field(row, r.post.caveats.joined_flags(";"));
  append_derived(row, r);
}

std::vector<std::string> batch_table_header(FreeSet f) {
  std::vector<std::string> h;
  auto param = [&](const std::string& name, const std::string& unit) {
    h.push_back(name + " median [" + unit + "]");
    h.push_back(name + " 68 % interval");
    h.push_back(name + " 95 % interval");
  };
  if (f != FreeSet::bulk_density) param("friction-angle", "deg");
  if (f != FreeSet::friction_angle) param("bulk-density", "kg/m^3");
  for (const char* c : {"Fr", "regime", "projectile density [kg/m^3]", "flags", "warnings"})
    h.push_back(c);
  return h;
}

std::vector<std::string> batch_table_cells(const InvertReport& r) {
  auto m = [](double x) { return rounded_number(x, 5); };
  std::vector<std::string> c;
  for (const auto& ps : r.post.parameters) {
    c.push_back(m(ps.median));
    c.push_back("[" + m(ps.ci68_lo) + ", " + m(ps.ci68_hi) + "]");
    c.push_back("[" + m(ps.ci95_lo) + ", " + m(ps.ci95_hi) + "]");
  }
  c.push_back(over_impacts(r, [&](const ImpactInputs& in) { return m(in.froude); }));
  c.push_back(over_impacts(r, [](const ImpactInputs& in) { return in.regime; }));
  c.push_back(over_impacts(r, [&](const ImpactInputs& in) {
    return m(in.projectile_density_kgpm3) + (in.density_from_sphere ? " (sphere)" : "");
  }));
  c.push_back(flags_cell(r.post.caveats));
  c.push_back(warnings_cell(r.post.caveats));
  return c;
}

}  // namespace regolith::cli
