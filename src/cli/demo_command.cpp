// `regolith demo`.
#include <cmath>
#include <ostream>
#include <sstream>

#include "regolith/cli/errors.h"
#include "regolith/cli/invert_command.h"
#include "regolith/cli/output.h"
#include "regolith/cli/predict_command.h"

namespace regolith::cli {

// The built-in default case: the forward model's Froude collapse, then the tool's main job, a
// friction angle with bands from a measured depth, with its figure.
int demo_command(const std::vector<std::string>& all_args, std::ostream& out, std::ostream& err) {
  std::string plot = "regolith-demo-posterior.png";
  // --quiet is accepted as by every command; the demo takes well under a second and shows no
  // progress counter anyway.
  std::vector<std::string> args;
  for (const auto& a : all_args)
    if (a != "--quiet") args.push_back(a);
  if (!args.empty() && args[0] == "--help") {
    out << "Usage: regolith demo [--plot FILE.png] [--quiet]\n\n"
           "1. Predicts the paper's 1 kg, 10 cm sphere on glass beads (22 deg, 1400 kg/m^3) at\n"
           "   Earth (9.81 m/s^2) and Phobos (0.006 m/s^2, paper Table 2) gravity for Fr 0, 1, 3, 10.\n"
           "2. Inverts a depth measured on Phobos (7.4 +/- 0.5 cm at 0.1 +/- 0.005 m/s, bulk\n"
           "   density 1400 +/- 100 kg/m^3) for the friction angle, with 68 % and 95 % bands, and\n"
           "   draws the posterior to FILE.png (default regolith-demo-posterior.png).\n\n"
           "Options:\n"
           "  --help            show this help\n"
           "  --plot FILE.png   where the posterior figure goes\n"
           "  --quiet           accepted as by every command (the demo shows no progress)\n";
    return kExitOk;
  }
  if (args.size() == 2 && args[0] == "--plot") {
    plot = args[1];
  } else if (!args.empty()) {
    err << "regolith demo: " << args[0] << " is not an option of demo (see regolith demo --help)\n";
    return kExitBadInput;
  }
  PredictSetup setup;
  std::vector<std::vector<std::string>> rows;
  for (double g : {9.81, 0.006}) {
    for (double fr : {0.0, 1.0, 3.0, 10.0}) {
      PredictInput in;
      in.mass = 1.0;
      in.diameter = 0.1;
      in.gravity = g;
      in.velocity = fr * std::sqrt(g * 0.1);
      in.friction_angle = 22.0;
      in.bulk_density = 1400.0;
      const model::Prediction p = predict_case(in, setup, FieldNamer{});
      rows.push_back({rounded_number(g), rounded_number(*in.velocity), rounded_number(p.froude),
                      model::regime_name(p.regime), rounded_number(p.z_stop_m * 100.0), rounded_number(p.z_stop_over_d),
                      rounded_number(p.t_stop_s), rounded_number(p.t_stop_scaled),
                      rounded_number(p.a_peak_mps2), p.method});
    }
  }
  std::ostringstream os;
  os << "1. Forward model: 1 kg, 10 cm sphere on glass beads (phi 22 deg, rho_g 1400 kg/m^3), "
        "Sunday et al. 2022 Eq. 12\n";
  os << render_table({"g [m/s^2]", "v_c [m/s]", "Fr", "regime", "z_stop [cm]", "z_stop/D",
                      "t_stop [s]", "t_stop/sqrt(D/g)", "a_peak [m/s^2]", "method"},
                     rows, false);
  os << "Same Fr, same z_stop/D and t_stop/sqrt(D/g) at both gravities: the Froude scaling.\n\n";
  os << "2. Inversion: the same sphere on Phobos (g 0.006 m/s^2) at 0.1 +/- 0.005 m/s stopped "
        "7.4 +/- 0.5 cm deep;\n   bulk density 1400 +/- 100 kg/m^3. Friction angle:\n";
  out << os.str();
  std::ostringstream inv_out, inv_err;
  const std::vector<std::string> inv{
      "--mass", "1", "--diameter", "0.1", "--gravity", "0.006", "--velocity", "0.1",
      "--velocity-sigma", "0.005", "--depth", "0.074", "--depth-sigma", "0.005", "--solve-for",
      "friction-angle", "--bulk-density", "1400", "--bulk-density-sigma", "100", "--plot", plot};
  int rc = invert_command(inv, inv_out, inv_err);
  if (rc != kExitOk && inv_err.str().find("needs gnuplot") != std::string::npos) {
    // No gnuplot on this machine: the numbers without the figure.
    std::vector<std::string> no_plot(inv.begin(), inv.end() - 2);
    inv_out.str("");
    rc = invert_command(no_plot, inv_out, inv_err);
    out << inv_out.str() << "(no figure: gnuplot is not installed)\n";
    return rc;
  }
  out << inv_out.str();
  err << inv_err.str();
  if (rc == kExitOk) out << "Figure: " << plot << " (posterior density with its 68 % and 95 % bands)\n";
  return rc;
}

}  // namespace regolith::cli
