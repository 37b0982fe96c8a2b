// regolith: one executable, one subcommand per job (DESIGN.md "Command-line contract"), dispatched
// from the command table (cli/command_table.h).
#include <csignal>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "regolith/cli/command_table.h"
#include "regolith/cli/errors.h"
#include "regolith/util/output_transaction.h"

namespace {

// A failed write of the results (a full disk, a closed pipe) must not look like success.
int finish(const std::string& cmd, int rc) {
  const std::string why = regolith::util::flush_stdout();
  if (why.empty()) return rc;
  std::cerr << "regolith " << cmd << ": standard output could not be written: " << why << '\n';
  return rc == regolith::cli::kExitOk ? regolith::cli::kExitInternal : rc;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace regolith::cli;
  // Staged outputs are removed on SIGINT and SIGTERM (exit 130, 143). A closed pipe on standard
  // output is reported by finish() instead of killing the process with SIGPIPE.
  regolith::util::install_interrupt_cleanup();
  std::signal(SIGPIPE, SIG_IGN);
  if (argc < 2) {
    std::cerr << usage_text();
    return kExitBadInput;
  }
  const std::string cmd = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << usage_text();
      return finish(cmd, kExitOk);
    }
    const CommandEntry entry = entry_for_word(cmd);
    if (!entry) {
      std::cerr << "regolith: command = " << cmd << " is unknown; commands: " << command_words()
                << '\n';
      return kExitBadInput;
    }
    return finish(cmd, entry(args, std::cout, std::cerr));
  } catch (const InputError& e) {
    std::cerr << "regolith " << cmd << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "regolith " << cmd << ": internal error: " << e.what() << '\n';
    return kExitInternal;
  }
}
