#include "regolith/cli/forecast_plots.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "regolith/cli/gnuplot.h"
#include "regolith/cli/output.h"

namespace regolith::cli {

namespace {

// gnuplot strings are single-quoted: a quote in a case's name would end one.
std::string quoted_safe(std::string s) {
  std::replace(s.begin(), s.end(), '\'', ' ');
  return s;
}

}  // namespace

void plot_forecast_widths(util::OutputTransaction& files, const std::string& path,
                          const std::vector<WidthCurve>& curves, const std::string& xunit,
                          const std::string& yname) {
  std::vector<std::pair<std::string, std::string>> blocks;
  std::ostringstream s;
  s << "set grid\nset logscale xy\nset autoscale xfix\nset key outside right top\n"
    << "set xlabel 'depth sigma " << xunit << "'\nset ylabel 'expected 68 % width of " << yname << "'\n"
    << "set title 'Forecast: the mean width of the 68 % interval against the depth sigma'\n";
  std::string plot;
  int i = 0;
  for (const WidthCurve& c : curves) {
    std::string d;
    for (const auto& [x, y] : c.points)
      if (y > 0.0) d += exact_number(x) + " " + exact_number(y) + "\n";
    if (d.empty()) continue;
    const std::string b = "c" + std::to_string(i++);
    blocks.push_back({b, d});
    plot += (plot.empty() ? "plot " : ", ") + std::string("$") + b +
            " using 1:2 with linespoints lw 2 pt 7 ps 0.6 title '" + quoted_safe(c.name) + "'";
  }
  if (plot.empty()) {   // no case gives a forecast: an empty frame that says so
    s << "unset logscale\nset label 'no case gives a posterior' at graph 0.5, 0.5 center\n"
      << "plot [0:1][0:1] -1 notitle\n";   // a line below the frame: gnuplot needs something to plot
  } else {
    s << plot << "\n";
  }
  render_png(files, path, "--plot", 1100, 600, blocks, s.str());
}

void plot_resolvable_region(util::OutputTransaction& files, const std::string& path,
                            const ResolvableFigure& fig,
                            const std::vector<inversion::ResolvablePoint>& pts) {
  std::string d;
  bool any = false;
  for (int i = 0; i < fig.n_froude; ++i) {
    for (int j = 0; j < fig.n_values; ++j) {
      const auto& p = pts[static_cast<std::size_t>(i) * fig.n_values + j];
      // gnuplot's missing value: a surface that does not stop the projectile is left blank.
      d += exact_number(p.froude) + " " + exact_number(p.value) + " " +
           (std::isfinite(p.width68) ? exact_number(p.width68) : std::string("NaN")) + "\n";
      any = any || std::isfinite(p.width68);
    }
    d += "\n";
  }
  const std::string& unit = fig.unit;
  std::ostringstream g;
  g << "set title '" << quoted_safe(fig.title) << ": 68 % width of " << fig.parameter
    << " from a noise-free reading, " << fig.sigmas << "'\nset tmargin 5\nset logscale x\n"
    << "set xlabel 'Froude number v / (g D)^{1/2}'\nset ylabel '" << fig.parameter << " [" << unit
    << "]'\nset cblabel '68 % width [" << unit << "]'\nset view map\n"
    << "set palette rgbformulae 33,13,10\nset key outside top center horizontal\n"
    << "set xrange [" << exact_number(pts.front().froude) << ":" << exact_number(pts.back().froude)
    << "]\nset yrange [" << exact_number(pts.front().value) << ":" << exact_number(pts.back().value)
    << "]\nset arrow from " << exact_number(fig.case_froude) << ", graph 0 to "
    << exact_number(fig.case_froude) << ", graph 1 nohead dt 2 lw 2 lc rgb 'black' front\n"
    << "set label 'case Fr' at " << exact_number(fig.case_froude) << ", graph 1.03 center\n";
  if (!any) {
    g << "set label 'no arrest anywhere in the map: nothing to resolve' at graph 0.5, 0.5 center front\n"
      << "unset colorbox\nplot -1e30 notitle\n";
  } else {
    g << "set contour base\nunset clabel\nset cntrparam levels discrete " << exact_number(fig.target)
      << "\nset pm3d map\nsplot $m using 1:2:3 with pm3d notitle, $m using 1:2:3 nosurface with lines "
      << "lw 3 lc rgb 'black' title 'width = " << rounded_number(fig.target, 3) << " " << unit
      << " (the target)'\n";
  }
  render_png(files, path, "--plot", 1000, 700, {{"m", d}}, g.str());
}

void plot_nothing_to_draw(util::OutputTransaction& files, const std::string& path,
                          const std::string& why) {
  render_png(files, path, "--plot", 1000, 700, {},
             "unset border\nunset tics\nset label '" + quoted_safe(why) +
                 "' at graph 0.5, 0.5 center\nplot [0:1][0:1] -1 notitle\n");
}

}  // namespace regolith::cli
