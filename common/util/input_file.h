#pragma once
// The one way every input file (part, gripper, --config file, stage .h5 file) is checked and
// opened. A folder or a FIFO given as an input is refused with a message that says so, and is
// never opened for reading: a FIFO would block until some other process wrote to it, a device
// would be read forever. Errors throw ebcs::InputError (exit code 3) naming the path.
#include <string>

namespace ebcs {

// The UTF-8 byte order mark some editors (Notepad, Excel exports) put at the start of a text.
inline constexpr char kUtf8Bom[] = "\xEF\xBB\xBF";

// Throws InputError unless `path` names (after following links) a regular file:
// "<path>: cannot open: No such file or directory", "<path>: is a directory, not a part file"
// (`kind` is "part file", "config file", "ebcs-samples file", ...), "<path>: is not a regular
// file (a FIFO)" (or a character device, a block device, a socket). Never opens the path.
void check_input_file(const std::string& path, const std::string& kind);

// check_input_file, then every byte of the file. The open is non-blocking and checked again on
// the open descriptor, so a FIFO put in place between the check and the open is refused too
// rather than waited on.
std::string read_input_file(const std::string& path, const std::string& kind);

// Removes a leading UTF-8 byte order mark; true if there was one.
bool strip_utf8_bom(std::string& text);

}  // namespace ebcs
