#pragma once
// --config files (common/util/cli.h): read with toml++ (one TOML parser, with a line for every
// key and a line and column for every syntax error), handed to CLI11 as its config items, with
// the path rule of path_option applied to the path options' values. Internal to ebcs_cli.
#include <CLI/CLI.hpp>

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace ebcs {

// One key of a config file and where it is: `name` in the tables `parents` (a table names a
// subcommand, as CLI11 reads it), at `line`; a table's own header has name "". `inputs` are
// its value's texts as CLI11 takes them (an array gives one per element).
struct ConfigKey {
  std::vector<std::string> parents;
  std::string name;
  int line = 0;
  std::vector<std::string> inputs;
  std::string fullname() const;
};

// The keys of a TOML text in document order. A syntax error is a CLI::ConfigError
// "FILE:LINE:COLUMN: <what toml++ says>" (exit 2, like any other bad option).
std::vector<ConfigKey> parse_config_keys(const std::string& text, const std::string& file);
std::vector<ConfigKey> read_config_keys(const std::string& file);

// CLI11's config reader on toml++, plus the path rule. CLI11 reads the config file after the
// command line and gives a config item only to an option the command line left empty, so
// rewriting the items here touches config values and never command-line ones. --config takes
// one file (CLI11 refuses a second), which is the file being read.
class TomlConfig : public CLI::Config {
 public:
  explicit TomlConfig(const CLI::App& app) : app_(app) {}
  void add_path(const CLI::Option* option) { paths_.insert(option); }

  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override;
  std::string to_config(const CLI::App*, bool, bool, std::string) const override;

 private:
  const CLI::Option* find_option(const CLI::ConfigItem& item) const;
  const CLI::App& app_;
  std::set<const CLI::Option*> paths_;
};

// The config file the parse read, or "".
std::string config_file_of(const CLI::App& app);
// The value of --config on the command line ("--config FILE" or "--config=FILE"), or "".
std::string config_argument(int argc, char** argv);

}  // namespace ebcs
