#include "regolith/cli/gnuplot.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "regolith/cli/errors.h"

namespace regolith::cli {

void render_png(const std::string& path, const std::string& field, int width_px, int height_px,
                const std::vector<std::pair<std::string, std::string>>& blocks,
                const std::string& script) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + ".png";
  const std::string log = tmp + ".log";
  {
    std::ofstream probe(tmp, std::ios::binary | std::ios::trunc);
    if (!probe) throw InputError(field + " = " + path + " cannot be written (folder missing or read-only)");
  }
  std::ostringstream s;
  s << "set terminal pngcairo size " << width_px << "," << height_px
    << " enhanced font 'sans,10'\nset output '" << tmp << "'\n";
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
    std::remove(tmp.c_str());
    if (status == 127 * 256 || last.find("not found") != std::string::npos)
      throw InputError(field + " = " + path + " needs gnuplot, which is not installed "
                       "(apt-get install gnuplot-nox)");
    throw InputError(field + " = " + path + ": gnuplot failed: " + last);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(field + " = " + path + " cannot be written");
  }
}

}  // namespace regolith::cli
