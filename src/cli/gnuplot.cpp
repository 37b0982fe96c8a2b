#include "regolith/cli/gnuplot.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "regolith/cli/errors.h"
#include "regolith/util/output_transaction.h"

namespace regolith::cli {

void render_png(util::OutputTransaction& outputs, const std::string& path, const std::string& field,
                int width_px, int height_px,
                const std::vector<std::pair<std::string, std::string>>& blocks,
                const std::string& script) {
  // gnuplot draws into the output's staging file; its messages go to a log in the temporary
  // folder (never beside the figure), read back for the error line and removed.
  static std::atomic<unsigned> serial{0};
  const std::string staged = outputs.staging_path(path);
  const std::string log = (std::filesystem::temp_directory_path() /
                           ("regolith-gnuplot-" + std::to_string(::getpid()) + "-" +
                            std::to_string(serial++) + ".log"))
                              .string();
  std::ostringstream s;
  s << "set terminal pngcairo size " << width_px << "," << height_px
    << " enhanced font 'sans,10'\nset output '" << staged << "'\n";
  for (const auto& [name, rows] : blocks) s << "$" << name << " << EOD\n" << rows << "EOD\n";
  s << script << "\nunset output\n";
  const std::string cmd = "gnuplot 2> '" + log + "'";
  FILE* pipe = ::popen(cmd.c_str(), "w");
  int status = -1;
  if (pipe) {
    const std::string text = s.str();
    std::fwrite(text.data(), 1, text.size(), pipe);
    status = ::pclose(pipe);
  }
  std::string last;
  {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) last = line;
  }
  std::remove(log.c_str());
  if (status != 0) {
    if (status == 127 * 256 || last.find("not found") != std::string::npos)
      throw ToolError(field + " = " + path + " needs gnuplot, which is not installed "
                      "(apt-get install gnuplot-nox)");
    throw ToolError(field + " = " + path + ": gnuplot failed: " + last);
  }
}

}  // namespace regolith::cli
