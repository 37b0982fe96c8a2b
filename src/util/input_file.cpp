#include "regolith/util/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "regolith/util/errors.h"

namespace regolith::util {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& path, const std::string& why) {
  throw InputError((field.empty() ? path : field + " = " + path) + " " + why);
}

void check_status(const std::string& path, const std::string& field) {
  if (path.empty())
    throw InputError((field.empty() ? std::string("the file name") : field) +
                     " is empty: expected a file path");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) fail(field, path, "does not exist");
    fail(field, path, std::string("cannot be read (") + std::strerror(errno) + ")");
  }
  if (S_ISDIR(st.st_mode)) fail(field, path, "is a directory, not a file");
}

std::string read_stream(int fd, const std::string& path, const std::string& field) {
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      fail(field, path, std::string("cannot be read (") + std::strerror(errno) + ")");
    }
    if (text.size() + static_cast<std::size_t>(got) > kMaxInputBytes)
      fail(field, path, "is larger than 1 GiB");
    text.append(buf, static_cast<std::size_t>(got));
  }
  return text;
}

}  // namespace

void check_input_file(const std::string& path, const std::string& field) {
  check_status(path, field);
  if (::access(path.c_str(), R_OK) != 0)
    fail(field, path, std::string("cannot be read (") + std::strerror(errno) + ")");
}

std::string read_input_file(const std::string& path, const std::string& field, bool allow_stdin) {
  if (allow_stdin && path == "-") {
    std::cout.flush();   // nothing of ours is interleaved with a prompt on a terminal
    return read_stream(STDIN_FILENO, "-", field);
  }
  check_status(path, field);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(field, path, std::string("cannot be read (") + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) &&
      static_cast<std::size_t>(st.st_size) > kMaxInputBytes) {
    ::close(fd);
    fail(field, path, "is larger than 1 GiB");
  }
  try {
    std::string text = read_stream(fd, path, field);
    ::close(fd);
    return text;
  } catch (...) {
    ::close(fd);
    throw;
  }
}

}  // namespace regolith::util
