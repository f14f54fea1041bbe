#pragma once
// Helpers shared by the tests: paths to the repository's data/ and the built executables,
// temporary folders, running a command.
#include <string>

namespace ebcs::test {

std::string data_path(const std::string& relative);    // <repo>/data/<relative>
std::string bin_path(const std::string& exe);          // <build>/bin/<exe>
std::string source_path(const std::string& relative);  // <repo>/<relative>

// A fresh empty folder, removed at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};
CommandResult run_command(const std::string& command);

std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);
bool file_exists(const std::string& path);

}  // namespace ebcs::test
