// Reading a user's input file. One place tells a folder, a missing file, an unreadable file and
// standard input apart, so that every command names the problem in the same words instead of
// letting a stream library fail with an allocation error on a folder.
#pragma once

#include <cstddef>
#include <string>

namespace regolith::util {

// Files larger than this are refused rather than read: a character device such as /dev/zero
// would otherwise be read until memory runs out. 1 GiB holds 2e7 trace rows.
constexpr std::size_t kMaxInputBytes = std::size_t{1} << 30;

// The whole content of `path`, or of standard input when `path` is "-" and `allow_stdin`.
// Throws InputError "FIELD = PATH does not exist" / "is a directory, not a file" /
// "cannot be read (REASON)" / "is larger than 1 GiB"; with an empty `field`, "PATH does not
// exist" and so on, for a library whose caller names the field. A FIFO or a device is read as a
// stream.
std::string read_input_file(const std::string& path, const std::string& field,
                            bool allow_stdin = false);

// The same checks without reading, for readers that open the file themselves.
void check_input_file(const std::string& path, const std::string& field);

}  // namespace regolith::util
