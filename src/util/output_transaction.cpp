#include "regolith/util/output_transaction.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <system_error>

#include "regolith/util/errors.h"

namespace fs = std::filesystem;

namespace regolith::util {
namespace {

// --- Interrupt cleanup -------------------------------------------------------------------------
// A signal handler may only call async-signal-safe functions, so the staging paths it removes
// live in a fixed table of C strings rather than in the transactions' std::strings.
constexpr int kSlots = 256;
constexpr std::size_t kPathBytes = 4096;
char g_slot_path[kSlots][kPathBytes];
std::atomic<bool> g_slot_used[kSlots];
std::mutex g_slot_mutex;   // taken by slot allocation only, never in the handler
std::atomic<unsigned> g_stage_counter{0};

int claim_slot(const std::string& path) {
  if (path.size() >= kPathBytes) return -1;   // not removable on a signal; still removed normally
  std::lock_guard<std::mutex> lock(g_slot_mutex);
  for (int i = 0; i < kSlots; ++i) {
    if (!g_slot_used[i].load()) {
      std::memcpy(g_slot_path[i], path.c_str(), path.size() + 1);
      g_slot_used[i].store(true);
      return i;
    }
  }
  return -1;
}

void release_slot(int slot) {
  if (slot >= 0) g_slot_used[slot].store(false);
}

extern "C" void remove_staged_and_exit(int signo) {
  for (int i = 0; i < kSlots; ++i)
    if (g_slot_used[i].load()) ::unlink(g_slot_path[i]);
  ::_exit(128 + signo);
}

// --- Paths -------------------------------------------------------------------------------------
std::string errno_text() { return std::strerror(errno); }

// Follows a chain of symbolic links to the file they name (which may not exist yet).
fs::path follow_links(const fs::path& p) {
  fs::path cur = p;
  std::error_code ec;
  for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(cur, ec)); ++hops) {
    const fs::path to = fs::read_symlink(cur, ec);
    if (ec) break;
    cur = to.is_absolute() ? to : cur.parent_path() / to;
  }
  return cur;
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  const bool ea = ::stat(a.c_str(), &sa) == 0, eb = ::stat(b.c_str(), &sb) == 0;
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;
  std::error_code ec1, ec2;
  const fs::path ca = fs::weakly_canonical(fs::absolute(a), ec1);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b), ec2);
  return !ec1 && !ec2 && ca == cb;
}

fs::path folder_of(const fs::path& target) {
  const fs::path parent = target.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

std::string staging_prefix(const fs::path& target) {
  return "." + target.filename().string() + ".regolith-";
}

// Removes staging files of `target` left by a process that no longer runs (killed by SIGKILL,
// which no handler sees). A live process's staging files are left alone.
void sweep_stale(const fs::path& target) {
  const std::string prefix = staging_prefix(target);
  std::error_code ec;
  for (fs::directory_iterator it(folder_of(target), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0 || name.size() < 4 ||
        name.compare(name.size() - 4, 4, ".tmp") != 0)
      continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      fs::remove(it->path(), rm);
    }
  }
}

void write_all(int fd, std::string_view content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::system_error(errno, std::generic_category());
    }
    done += static_cast<std::size_t>(n);
  }
}

std::string read_whole(const std::string& path) {
  std::string text;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::system_error(errno, std::generic_category());
  char buf[1 << 16];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      throw std::system_error(e, std::generic_category());
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

}  // namespace

// --- The transaction ---------------------------------------------------------------------------
OutputTransaction::~OutputTransaction() {
  for (auto& o : outputs_) discard(o);
}

void OutputTransaction::discard(Output& o) {
  if (!o.staged.empty()) ::unlink(o.staged.c_str());
  release_slot(o.slot);
  o.slot = -1;
  o.staged.clear();
  o.content.clear();
  o.has_content = false;
}

void OutputTransaction::add_input(const std::string& field, const std::string& path) {
  if (path.empty() || path == "-") return;
  inputs_.emplace_back(field, path);
}

void OutputTransaction::declare(const std::string& field, const std::string& path,
                                bool may_replace_input) {
  if (path.empty()) throw InputError(field + " is empty: expected a file path");
  // stat() follows every link, /proc's magic ones too (/dev/stdout names a pipe or a terminal
  // that has no path to rename over): a target that is not a regular file is opened and written
  // through the path as given.
  struct stat st {};
  bool write_through = false;
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode))
      throw InputError(field + " = " + path + " is a directory: expected a file path");
    write_through = !S_ISREG(st.st_mode);
  }
  const fs::path target = write_through ? fs::path(path) : follow_links(path);
  for (const auto& [in_field, in_path] : inputs_)
    if (!may_replace_input && same_file(target.string(), in_path))
      throw InputError(field + " = " + path + " is also the input " + in_field +
                       ": refusing to write over an input");
  for (const auto& o : outputs_)
    if (same_file(target.string(), o.target))
      throw InputError(field + " = " + path + " is also the output " + o.field +
                       ": give each output its own file");
  if (!write_through) {
    const fs::path folder = folder_of(target);
    struct stat fst {};
    if (::stat(folder.c_str(), &fst) != 0 || !S_ISDIR(fst.st_mode))
      throw InputError(field + " = " + path + " cannot be written: folder " + folder.string() +
                       " does not exist");
    if (::access(folder.c_str(), W_OK | X_OK) != 0)
      throw InputError(field + " = " + path + " cannot be written: folder " + folder.string() +
                       " is not writable (" + errno_text() + ")");
    sweep_stale(target);
  }
  outputs_.push_back({field, path, target.string(), write_through, {}, {}, false, -1});
}

bool OutputTransaction::declared(const std::string& path) const {
  for (const auto& o : outputs_)
    if (o.path == path) return true;
  return false;
}

OutputTransaction::Output& OutputTransaction::find(const std::string& path) {
  for (auto& o : outputs_)
    if (o.path == path) return o;
  // A broken invariant of the calling command, not the user's input.
  throw std::logic_error("output " + path + " was staged without being declared");
}

std::string OutputTransaction::staging_path(const std::string& path) {
  Output& o = find(path);
  if (!o.staged.empty()) return o.staged;
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(g_stage_counter++) + ".tmp";
  const fs::path target(o.target);
  // A device's folder (/dev) is no place for a staging file: those go to the temporary folder.
  const fs::path staged = o.write_through
                              ? fs::temp_directory_path() / ("regolith-" + tag)
                              : folder_of(target) / (staging_prefix(target) + tag);
  const int fd = ::open(staged.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0)
    throw InputError(o.field + " = " + o.path + " cannot be written (" + errno_text() + ")");
  ::close(fd);
  o.staged = staged.string();
  o.slot = claim_slot(o.staged);
  return o.staged;
}

void OutputTransaction::stage(const std::string& path, std::string_view content) {
  Output& o = find(path);
  if (o.write_through) {
    o.content.assign(content);
    o.has_content = true;
    return;
  }
  const std::string staged = staging_path(path);
  const int fd = ::open(staged.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  try {
    if (fd < 0) throw std::system_error(errno, std::generic_category());
    write_all(fd, content);
    if (::close(fd) != 0) throw std::system_error(errno, std::generic_category());
  } catch (const std::system_error& e) {
    discard(o);
    throw InputError(o.field + " = " + o.path + " cannot be written (" + e.code().message() + ")");
  }
}

void OutputTransaction::commit() {
  std::vector<Output*> renamed;
  auto roll_back = [&](Output& failed, const std::string& why) {
    for (Output* r : renamed) ::unlink(r->target.c_str());
    const std::string field = failed.field, path = failed.path;
    for (auto& o : outputs_) discard(o);
    std::string msg = field + " = " + path + " cannot be written (" + why + ")";
    if (!renamed.empty()) msg += "; the outputs already put in place were removed";
    throw InputError(msg);
  };
  // Renames first (they can be undone), then the write-through targets (they cannot).
  for (auto& o : outputs_) {
    if (o.write_through || o.staged.empty()) continue;
    if (std::rename(o.staged.c_str(), o.target.c_str()) != 0) roll_back(o, errno_text());
    release_slot(o.slot);
    o.slot = -1;
    o.staged.clear();
    renamed.push_back(&o);
  }
  for (auto& o : outputs_) {
    if (!o.write_through || (!o.has_content && o.staged.empty())) continue;
    try {
      const std::string content = o.has_content ? o.content : read_whole(o.staged);
      const int fd = ::open(o.target.c_str(), O_WRONLY | O_CLOEXEC);
      if (fd < 0) throw std::system_error(errno, std::generic_category());
      try {
        write_all(fd, content);
      } catch (...) {
        ::close(fd);
        throw;
      }
      if (::close(fd) != 0) throw std::system_error(errno, std::generic_category());
    } catch (const std::system_error& e) {
      roll_back(o, e.code().message());
    }
    discard(o);
  }
}

void install_interrupt_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = remove_staged_and_exit;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

std::string flush_stdout() {
  // The stream may have failed on an earlier write, whose errno is long gone: then only the
  // failure itself is known.
  const bool failed_before = !std::cout || std::ferror(stdout);
  errno = 0;
  std::cout.flush();
  const bool failed_now = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!failed_before && !failed_now) return {};
  if (!failed_before && errno != 0) return errno_text();
  return "a write failed (a full disk or a closed pipe)";
}

}  // namespace regolith::util
