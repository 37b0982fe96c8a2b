// Every file a command writes goes through one OutputTransaction: each output is checked when it
// is declared (before any work), staged beside its target while the command runs, and put in
// place together with the others at the end, or none is (DESIGN "Outputs are whole or nothing").
//
// POSIX has no atomic rename of several files, so commit() renames the staged files one after the
// other; if one rename fails, the outputs already put in place by this commit are removed (their
// earlier contents are lost) and commit() throws. A target that is a device, a FIFO or a socket is
// written through at commit, never replaced by a regular file; a symbolic link is followed, and
// the file it points to is replaced. Staging files are named `.NAME.regolith-PID-N.tmp` beside
// the target: they are removed when the transaction is dropped, when the process gets SIGINT or
// SIGTERM (install_interrupt_cleanup), and, after a SIGKILL, by the next transaction declaring
// the same target (a staging file whose process is gone is swept).
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace regolith::util {

class OutputTransaction {
 public:
  OutputTransaction() = default;
  ~OutputTransaction();   // removes whatever is staged and not committed
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;

  // A file the command reads (`field` names its option, e.g. "--batch"): no output may be
  // written over it. Paths that do not exist and "-" (standard input) are ignored.
  void add_input(const std::string& field, const std::string& path);

  // Declares the output `path` of option `field` (e.g. "--plot"). Throws InputError naming the
  // field when the path is empty, a folder, an input, another declared output, or its folder is
  // missing or not writable. Declare every output before the work starts. `may_replace_input`
  // is for the documented exception only: an interrupted resumed run writes back to the
  // checkpoint it read.
  void declare(const std::string& field, const std::string& path, bool may_replace_input = false);

  // True when `path` was declared.
  bool declared(const std::string& path) const;

  // Stages the whole content of a declared output (replacing what was staged before).
  void stage(const std::string& path, std::string_view content);

  // A staging file for a declared output that another process writes (e.g. a figure renderer);
  // whatever is in that file at commit is what is put in place.
  std::string staging_path(const std::string& path);

  // Puts every staged output in place, in declaration order. Outputs declared but never staged
  // are skipped (a command may decide late not to write one). Throws InputError naming the field
  // when a rename or a write-through fails, after removing what this commit already put in place.
  void commit();

 private:
  struct Output {
    std::string field;
    std::string path;      // as given, for messages
    std::string target;    // symlinks followed
    bool write_through;    // a device, FIFO or socket: written, not renamed over
    std::string staged;    // staging file beside the target (empty until staged)
    std::string content;   // for write-through targets staged from memory
    bool has_content = false;
    int slot = -1;         // interrupt-cleanup registry slot of `staged`
  };
  Output& find(const std::string& path);
  void discard(Output& o);

  std::vector<std::pair<std::string, std::string>> inputs_;   // field, path
  std::vector<Output> outputs_;
};

// Installs SIGINT and SIGTERM handlers that remove every staging file of every live transaction
// and exit 128 + the signal number (130 for SIGINT). A command with its own SIGINT handling (the
// DEM writes a checkpoint) installs its handler after this one; SIGTERM still cleans up.
void install_interrupt_cleanup();

// Flushes standard output; a failed write (a full disk, a closed pipe) is an error, not exit 0.
// Returns an empty string on success, else the reason ("No space left on device").
std::string flush_stdout();

}  // namespace regolith::util
