#include "regolith/cli/command_table.h"

#include <sstream>

#include "regolith/cli/calibrate_command.h"
#include "regolith/cli/cases_command.h"
#include "regolith/cli/dem_command.h"
#include "regolith/cli/forecast_command.h"
#include "regolith/cli/invert_command.h"
#include "regolith/cli/predict_command.h"
#include "regolith/cli/sbc_command.h"
#include "regolith/cli/sensitivity_command.h"
#include "regolith/cli/telemetry_command.h"

namespace regolith::cli {
namespace {

using K = OptionKind;
const std::vector<std::string> kAllFormats{"table", "markdown", "json", "csv"};

// Options several commands share, spelled once.
std::vector<OptionSpec> projectile_options() {
  return {{"mass", K::number, "kg"},
          {"diameter", K::number, "m"},
          {"gravity", K::number, "m/s^2"},
          {"velocity", K::number, "m/s"},
          {"froude", K::number, "-"},
          {"projectile-density", K::number, "kg/m^3"},
          {"area", K::number, "m^2"}};
}

std::vector<OptionSpec> dem_material_options() {
  return {{"projectile-diameter", K::number, "m"}, {"projectile-mass", K::number, "kg"},
          {"bead-diameter", K::number, "m"},       {"youngs-modulus", K::number, "Pa"},
          {"contact-time", K::number, "s"},        {"restitution", K::number, "-"},
          {"friction", K::number, "-"},            {"rolling-friction", K::number, "-"}};
}

std::vector<OptionSpec> dem_scene_options() {
  return {{"scene", K::choice, ""},
          {"froude-max", K::number, "-"},
          {"container-diameter", K::number, "m"},
          {"bed-depth", K::number, "m"}};
}

std::vector<OptionSpec> liggghts_options() {
  return {{"engine", K::choice, ""},      {"ranks", K::integer, "-"},
          {"mpirun", K::text, ""},        {"run-dir", K::output_folder, ""},
          {"write-only", K::output_folder, ""}, {"read-back", K::input_folder, ""}};
}

template <class... Lists>
std::vector<OptionSpec> join(std::vector<OptionSpec> first, const Lists&... rest) {
  (first.insert(first.end(), rest.begin(), rest.end()), ...);
  return first;
}

int dem_prepare(const std::vector<std::string>& a, std::ostream& o, std::ostream& e) {
  std::vector<std::string> args{"prepare"};
  args.insert(args.end(), a.begin(), a.end());
  return dem_command(args, o, e);
}
int dem_impact(const std::vector<std::string>& a, std::ostream& o, std::ostream& e) {
  std::vector<std::string> args{"impact"};
  args.insert(args.end(), a.begin(), a.end());
  return dem_command(args, o, e);
}
int dem_sweep(const std::vector<std::string>& a, std::ostream& o, std::ostream& e) {
  std::vector<std::string> args{"sweep"};
  args.insert(args.end(), a.begin(), a.end());
  return dem_command(args, o, e);
}

std::vector<CommandSpec> build_table() {
  std::vector<CommandSpec> t;
  t.push_back({"predict", "depth, duration and peak deceleration of one impact, or a --batch of them",
               predict_command, kAllFormats,
               join(projectile_options(),
                    std::vector<OptionSpec>{{"help", K::help, ""},
                                            {"friction-angle", K::number, "deg"},
                                            {"bulk-density", K::number, "kg/m^3"},
                                            {"alpha", K::number, "-"},
                                            {"eta", K::number, "-"},
                                            {"z1-ratio", K::number, "-"},
                                            {"f0-prime", K::number, "kg"},
                                            {"h-prime", K::number, "kg"},
                                            {"law", K::choice, ""},
                                            {"law-param", K::text, ""},
                                            {"constants", K::input_file, ""},
                                            {"method", K::choice, ""},
                                            {"rtol", K::number, "-"},
                                            {"trajectory", K::output_file, ""},
                                            {"samples", K::integer, "-"},
                                            {"trajectory-spacing", K::choice, ""},
                                            {"batch", K::input_file, ""},
                                            {"keep-going", K::flag, ""},
                                            {"quiet", K::flag, ""},
                                            {"format", K::format, ""}})});
  t.push_back({"invert",
               "friction angle or bulk density from a measured depth (and duration), with bands",
               invert_command, kAllFormats,
               join(projectile_options(),
                    std::vector<OptionSpec>{{"help", K::help, ""},
                                            {"mass-sigma", K::number, "kg"},
                                            {"diameter-sigma", K::number, "m"},
                                            {"velocity-sigma", K::number, "m/s"},
                                            {"depth", K::number, "m"},
                                            {"depth-sigma", K::number, "m"},
                                            {"duration", K::number, "s"},
                                            {"duration-sigma", K::number, "s"},
                                            {"gravity-sigma", K::number, "m/s^2"},
                                            {"friction-angle", K::number, "deg"},
                                            {"friction-angle-sigma", K::number, "deg"},
                                            {"bulk-density", K::number, "kg/m^3"},
                                            {"bulk-density-sigma", K::number, "kg/m^3"},
                                            {"friction-angle-range", K::list, "deg"},
                                            {"bulk-density-range", K::list, "kg/m^3"},
                                            {"alpha", K::number, "-"},
                                            {"alpha-sigma", K::number, "-"},
                                            {"eta", K::number, "-"},
                                            {"eta-sigma", K::number, "-"},
                                            {"z1-ratio", K::number, "-"},
                                            {"z1-ratio-sigma", K::number, "-"},
                                            {"solve-for", K::choice, ""},
                                            {"method", K::choice, ""},
                                            {"seed", K::integer, "-"},
                                            {"walkers", K::integer, "-"},
                                            {"steps", K::integer, "-"},
                                            {"max-steps", K::integer, "-"},
                                            {"samples", K::output_file, ""},
                                            {"constants", K::input_file, ""},
                                            {"nuisance-points", K::integer, "-"},
                                            {"posterior", K::output_file, ""},
                                            {"plot", K::output_file, ""},
                                            {"batch", K::input_file, ""},
                                            {"keep-going", K::flag, ""},
                                            {"threads", K::integer, "-"},
                                            {"quiet", K::flag, ""},
                                            {"format", K::format, ""}})});
  t.push_back({"telemetry",
               "impact speed, depth, duration and peak from an accelerometer trace (--invert)",
               telemetry_command, kAllFormats,
               {{"help", K::help, ""},
                {"input", K::input_file, ""},
                {"gravity", K::number, "m/s^2"},
                {"diameter", K::number, "m"},
                {"mass", K::number, "kg"},
                {"impact-time", K::number, "s"},
                {"velocity", K::number, "m/s"},
                {"velocity-sigma", K::number, "m/s"},
                {"cutoff-tstar", K::number, "-"},
                {"vstar-threshold", K::number, "-"},
                {"bulk-density", K::number, "kg/m^3"},
                {"bulk-density-sigma", K::number, "kg/m^3"},
                {"friction-angle", K::number, "deg"},
                {"friction-angle-sigma", K::number, "deg"},
                {"columns", K::text, ""},
                {"axis", K::choice, ""},
                {"time-unit", K::choice, ""},
                {"accel-unit", K::choice, ""},
                {"signal", K::choice, ""},
                {"positive", K::choice, ""},
                {"no-filter", K::flag, ""},
                {"released-at-start", K::flag, ""},
                {"output", K::output_file, ""},
                {"plot", K::output_file, ""},
                {"format", K::format, ""},
                {"invert", K::flag, ""},
                {"solve-for", K::choice, ""},
                {"no-duration", K::flag, ""},
                {"model-sigma", K::number, "-"}}});
  t.push_back({"sbc", "simulation-based calibration table of the inversion's intervals",
               sbc_command, kAllFormats,
               {{"help", K::help, ""},
                {"draws", K::integer, "-"},
                {"seed", K::integer, "-"},
                {"threads", K::integer, "-"},
                {"quiet", K::flag, ""},
                {"format", K::format, ""}}});
  // The end-to-end mode of sbc, with options of its own: a row of its own, so that its --help is
  // checked against them (main reaches it through sbc's entry).
  t.push_back({"sbc --from-trace",
               "end-to-end calibration: synthetic traces through telemetry and the inversion",
               sbc_command, kAllFormats,
               {{"help", K::help, ""},
                {"draws", K::integer, "-"},
                {"seed", K::integer, "-"},
                {"threads", K::integer, "-"},
                {"only", K::text, ""},
                {"width-table", K::flag, ""},
                {"model-sigma", K::number, "-"},
                {"model-sigma-duration", K::number, "-"},
                {"quiet", K::flag, ""},
                {"format", K::format, ""}}});
  t.push_back({"cases", "mission-case table (paper Table 2) from case files: Fr, regime, depth band",
               cases_command, kAllFormats,
               {{"help", K::help, ""},
                {"format", K::format, ""},
                {"angle-samples", K::integer, "-"},
                {"constants", K::input_file, ""},
                {"forecast", K::flag, ""},
                {"draws", K::integer, "-"},
                {"paths", K::input_path, ""}}});
  t.push_back({"forecast",
               "before the mission: expected interval widths per case for a stated accuracy",
               forecast_command, kAllFormats,
               {{"help", K::help, ""},
                {"depth-sigma", K::list, "m"},
                {"duration-sigma", K::text, "s"},
                {"no-duration", K::flag, ""},
                {"velocity-sigma", K::number, "m/s"},
                {"bulk-density-sigma", K::number, "kg/m^3"},
                {"friction-angle-sigma", K::number, "deg"},
                {"solve-for", K::choice, ""},
                {"target-width", K::number, "-"},
                {"draws", K::integer, "-"},
                {"seed", K::integer, "-"},
                {"threads", K::integer, "-"},
                {"plot", K::output_prefix, ""},
                {"format", K::format, ""},
                {"quiet", K::flag, ""},
                {"paths", K::input_path, ""}}});
  t.push_back({"calibrate",
               "fit f'_o, h', z'_1 (and alpha, eta) to (Fr, depth) data; rank the Table 1 laws",
               calibrate_command, {"table", "json"},
               {{"help", K::help, ""},
                {"fr-range", K::list, "-"},
                {"any-regime", K::flag, ""},
                {"mass", K::number, "kg"},
                {"diameter", K::number, "m"},
                {"projectile-density", K::number, "kg/m^3"},
                {"friction-angle", K::number, "deg"},
                {"bulk-density", K::number, "kg/m^3"},
                {"gravity", K::number, "m/s^2"},
                {"starts", K::integer, "-"},
                {"no-laws", K::flag, ""},
                {"out", K::output_file, ""},
                {"format", K::format, ""},
                {"data", K::input_file, ""}}});
  t.push_back({"sensitivity",
               "depth against friction angle, density and Fr (paper Figs. 11-12), CSV and PNG",
               sensitivity_command, {},
               {{"help", K::help, ""},
                {"mass", K::number, "kg"},
                {"diameter", K::number, "m"},
                {"projectile-density", K::number, "kg/m^3"},
                {"froude", K::list, "-"},
                {"bulk-density", K::number, "kg/m^3"},
                {"friction-angle", K::number, "deg"},
                {"friction-angle-range", K::list, "deg"},
                {"bulk-density-range", K::list, "kg/m^3"},
                {"samples", K::integer, "-"},
                {"material", K::input_file, ""},
                {"fr-max", K::number, "-"},
                {"constants", K::input_file, ""},
                {"observed-depth", K::number, "m"},
                {"out", K::output_prefix, ""},
                {"plot", K::flag, ""}}});
  t.push_back({"demo", "the paper's 1 kg, 10 cm sphere on glass beads at Earth and Phobos gravity",
               demo_command, {},
               {{"help", K::help, ""}, {"plot", K::output_file, ""}, {"quiet", K::flag, ""}}});
  t.push_back({"dem prepare", "embedded DEM: settle a bed of glass beads, relax it to a gravity",
               dem_prepare, kAllFormats,
               join(std::vector<OptionSpec>{{"help", K::help, ""},
                                            {"gravity", K::number, "m/s^2"},
                                            {"out", K::output_file, ""},
                                            {"seed", K::integer, "-"},
                                            {"threads", K::integer, "-"},
                                            {"kinetic-threshold", K::number, "-"},
                                            {"max-stage-time", K::number, "s"},
                                            {"relax-threshold", K::number, "-"},
                                            {"checkpoint", K::output_file, ""},
                                            {"checkpoint-every", K::number, "min"},
                                            {"resume", K::input_file, ""},
                                            {"quiet", K::flag, ""},
                                            {"format", K::format, ""}},
                    dem_scene_options(), dem_material_options(), liggghts_options())});
  t.push_back({"dem impact", "embedded DEM: one impact on a bed, z_stop, t_stop, a_peak, a trace",
               dem_impact, kAllFormats,
               join(std::vector<OptionSpec>{{"help", K::help, ""},
                                            {"bed", K::input_file, ""},
                                            {"velocity", K::number, "m/s"},
                                            {"froude", K::number, "-"},
                                            {"trace", K::output_file, ""},
                                            {"seed", K::integer, "-"},
                                            {"threads", K::integer, "-"},
                                            {"time-cap", K::number, "s"},
                                            {"checkpoint", K::output_file, ""},
                                            {"resume", K::input_file, ""},
                                            {"quiet", K::flag, ""},
                                            {"format", K::format, ""}},
                    liggghts_options())});
  t.push_back({"dem sweep", "embedded DEM: beds at several gravities, impacts over a Froude range",
               dem_sweep, {},
               join(std::vector<OptionSpec>{{"help", K::help, ""},
                                            {"froude", K::list, "-"},
                                            {"gravity", K::list, "m/s^2"},
                                            {"out", K::output_file, ""},
                                            {"bed-dir", K::output_folder, ""},
                                            {"seed", K::integer, "-"},
                                            {"threads", K::integer, "-"},
                                            {"max-stage-time", K::number, "s"},
                                            {"quiet", K::flag, ""}},
                    dem_scene_options(), dem_material_options())});
  return t;
}

}  // namespace

const std::vector<CommandSpec>& command_table() {
  static const std::vector<CommandSpec> table = build_table();
  return table;
}

const CommandSpec* find_command(std::string_view name) {
  for (const auto& c : command_table())
    if (c.name == name) return &c;
  return nullptr;
}

CommandEntry entry_for_word(std::string_view word) {
  if (const CommandSpec* c = find_command(word)) return c->run;
  // dem's subcommands share one entry that reads the subcommand word itself (and prints the
  // group's help when there is none).
  if (word == "dem") return dem_command;
  return nullptr;
}

std::string command_words() {
  std::string words, last;
  for (const auto& c : command_table()) {
    const std::string word = c.name.substr(0, c.name.find(' '));
    if (word == last) continue;
    last = word;
    words += (words.empty() ? "" : ", ") + word;
  }
  return words;
}

std::string usage_text() {
  std::ostringstream s;
  s << "Usage: regolith COMMAND [OPTIONS]   (regolith COMMAND --help for each)\n\n"
       "Reads a granular surface from a slow impact (Sunday et al. 2022, A&A, \"A gravity-scaled\n"
       "collision model for slow interactions\").\n\nCommands:\n";
  std::string last_word;
  for (const auto& c : command_table()) {
    const std::string word = c.name.substr(0, c.name.find(' '));
    if (word == last_word) continue;   // one line for dem and its subcommands
    last_word = word;
    std::string line = "  " + word;
    line.resize(14, ' ');
    s << line << (word == "dem" ? "embedded DEM: prepare a bed, run an impact, sweep Froude numbers"
                                : c.summary)
      << '\n';
  }
  s << "\nExample:\n"
       "  regolith predict --mass 1 --diameter 0.1 --gravity 9.81 --velocity 1 \\\n"
       "                   --friction-angle 22 --bulk-density 1400\n";
  return s.str();
}

}  // namespace regolith::cli
