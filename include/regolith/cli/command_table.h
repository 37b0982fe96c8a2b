// The registry of regolith's commands: for each, its entry point, the formats it prints and every
// option with what it is (a number with its unit, an input file, an output file, a folder, ...).
// main() dispatches from it, and the contract test (tests/cli/contract_test.cpp) is generated
// from it: the test checks each command's --help against the table, so an option added to a
// command without a row here fails the build's tests before it can escape them.
#pragma once

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace regolith::cli {

enum class OptionKind {
  number,          // a real number, in `unit`
  integer,         // a count or a seed
  choice,          // one word of a fixed set (e.g. --method)
  text,            // free text: a KEY=VALUE, a column list, a launcher
  list,            // several numbers: comma lists, LO:HI ranges, LO:HI:N sweeps
  flag,            // a switch without a value
  format,          // --format
  help,            // --help
  input_file,      // a file the command reads
  input_path,      // a file or a folder of files the command reads (cases' paths)
  input_folder,    // a folder the command reads (a finished LIGGGHTS run)
  output_file,     // a file the command writes (through the output transaction)
  output_prefix,   // the common prefix of several files the command writes
  output_folder,   // a folder the command creates or fills
};

struct OptionSpec {
  std::string name;   // without the leading "--"
  OptionKind kind;
  std::string unit;   // numbers: "kg", "m", "m/s^2", "deg", "s", "kg/m^3", "-" (none)
};

using CommandEntry = int (*)(const std::vector<std::string>& args, std::ostream& out,
                             std::ostream& err);

struct CommandSpec {
  std::string name;          // "predict", or "dem impact" for a subcommand
  std::string summary;       // one line for `regolith --help`
  CommandEntry run;          // takes the arguments after the command's name (subcommand included)
  std::vector<std::string> formats;   // what --format takes; empty: the command has no --format
  std::vector<OptionSpec> options;
};

// Every command and subcommand, in the order `regolith --help` lists them.
const std::vector<CommandSpec>& command_table();

// The entry of a command by its whole name ("predict", "dem impact"); nullptr if none.
const CommandSpec* find_command(std::string_view name);

// What `regolith WORD ARGS...` runs: a command's entry with ARGS, or for a word with
// subcommands ("dem") the group's entry, which reads the subcommand from ARGS; nullptr if the
// word is no command.
CommandEntry entry_for_word(std::string_view word);

// Every command word, comma-separated, for the unknown-command message.
std::string command_words();

// `regolith --help`: the commands and their summaries, from the table.
std::string usage_text();

}  // namespace regolith::cli
