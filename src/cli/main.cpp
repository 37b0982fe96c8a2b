// regolith: one executable, one subcommand per job (DESIGN.md "Command-line contract").
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "regolith/cli/calibrate_command.h"
#include "regolith/cli/cases_command.h"
#include "regolith/cli/dem_command.h"
#include "regolith/cli/errors.h"
#include "regolith/cli/invert_command.h"
#include "regolith/cli/predict_command.h"
#include "regolith/cli/sbc_command.h"
#include "regolith/cli/sensitivity_command.h"

namespace {

const char* kUsage =
    "Usage: regolith COMMAND [OPTIONS]   (regolith COMMAND --help for each)\n\n"
    "Reads a granular surface from a slow impact (Sunday et al. 2022, A&A, \"A gravity-scaled\n"
    "collision model for slow interactions\").\n\n"
    "Commands:\n"
    "  predict   depth, duration and peak deceleration of one impact, or a --batch of them\n"
    "  invert    friction angle or bulk density from a measured depth (and duration), with bands\n"
    "  sbc       simulation-based calibration table of the inversion's intervals\n"
    "  cases     mission-case table (paper Table 2) from case files: Fr, regime, depth band\n"
    "  calibrate fit f'_o, h', z'_1 (and alpha, eta) to (Fr, depth) data; rank the Table 1 laws\n"
    "  sensitivity depth against friction angle, density and Fr (paper Figs. 11-12), CSV and PNG\n"
    "  demo      the paper's 1 kg, 10 cm sphere on glass beads at Earth and Phobos gravity\n"
    "  dem       embedded DEM: prepare a bed, run an impact, sweep Froude numbers (docs/dem.md)\n\n"
    "Example:\n"
    "  regolith predict --mass 1 --diameter 0.1 --gravity 9.81 --velocity 1 \\\n"
    "                   --friction-angle 22 --bulk-density 1400\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace regolith::cli;
  if (argc < 2) {
    std::cerr << kUsage;
    return kExitBadInput;
  }
  const std::string cmd = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage;
      return kExitOk;
    }
    if (cmd == "predict") return predict_command(args, std::cout, std::cerr);
    if (cmd == "invert") return invert_command(args, std::cout, std::cerr);
    if (cmd == "sbc") return sbc_command(args, std::cout, std::cerr);
    if (cmd == "demo") return demo_command(args, std::cout, std::cerr);
    if (cmd == "dem") return dem_command(args, std::cout, std::cerr);
    if (cmd == "cases") return cases_command(args, std::cout, std::cerr);
    if (cmd == "calibrate") return calibrate_command(args, std::cout, std::cerr);
    if (cmd == "sensitivity") return sensitivity_command(args, std::cout, std::cerr);
    std::cerr << "regolith: command = " << cmd
              << " is unknown; commands: predict, invert, sbc, cases, calibrate, sensitivity, demo, dem\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "regolith " << cmd << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "regolith " << cmd << ": internal error: " << e.what() << '\n';
    return kExitInternal;
  }
}
