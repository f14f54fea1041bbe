#include "common/util/cli.h"

#include <tbb/global_control.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/util/errors.h"
#include "common/util/huge_pages.h"

namespace ebcs {

namespace {

// CLI11's TOML reader, plus the path rule of path_option. CLI11 reads the config file after
// the command line and gives a config item only to an option the command line left empty, so
// rewriting the items here touches config values and never command-line ones. --config takes
// one file (CLI11 refuses a second), which is the file being read.
class PathResolvingConfig : public CLI::ConfigTOML {
 public:
  explicit PathResolvingConfig(const CLI::App& app) : app_(app) {}
  void add_path(const CLI::Option* option) { paths_.insert(option); }

  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    std::vector<CLI::ConfigItem> items = CLI::ConfigTOML::from_config(input);
    const CLI::Option* config = app_.get_config_ptr();
    if (!config) return items;
    const std::string file =
        config->results().empty() ? config->get_default_str() : config->results().back();
    for (CLI::ConfigItem& item : items)
      if (paths_.count(find_option(item)))
        for (std::string& v : item.inputs) v = resolve_config_path(v, file);
    return items;
  }

 private:
  // The option an item fills, looked up as CLI11 does (subcommand sections, then --name,
  // -n, or a positional's name); nullptr if none.
  const CLI::Option* find_option(const CLI::ConfigItem& item) const {
    const CLI::App* app = &app_;
    try {
      for (const std::string& parent : item.parents) app = app->get_subcommand(parent);
    } catch (const CLI::OptionNotFound&) {
      return nullptr;
    }
    const CLI::Option* o = app->get_option_no_throw("--" + item.name);
    if (!o && item.name.size() == 1) o = app->get_option_no_throw("-" + item.name);
    if (!o) o = app->get_option_no_throw(item.name);
    return o;
  }

  const CLI::App& app_;
  std::set<const CLI::Option*> paths_;
};

}  // namespace

std::string resolve_config_path(const std::string& value, const std::string& config_file) {
  namespace fs = std::filesystem;
  if (value.empty() || fs::path(value).is_absolute()) return value;
  const fs::path folder = fs::weakly_canonical(fs::absolute(fs::path(config_file)).parent_path());
  return (folder / value).lexically_normal().string();
}

CLI::Option* path_option(CLI::App& app, CLI::Option* option) {
  auto config = std::dynamic_pointer_cast<PathResolvingConfig>(app.get_config_formatter());
  if (!config) throw std::logic_error("path_option: call add_common_options on this app first");
  config->add_path(option);
  return option;
}

void add_common_options(CLI::App& app, CommonOptions& common) {
  app.set_version_flag("--version", std::string(app.get_name()) + " (ebcs) " + EBCS_VERSION);
  app.config_formatter(std::make_shared<PathResolvingConfig>(app));
  app.set_config("--config", "",
                 "Read options from a TOML file (see configs/); relative paths in it are "
                 "relative to the file's folder");
  // A misspelt key in a config file is an error, not silently ignored.
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.add_option("--threads", common.threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet,-q", common.quiet, "No progress output on stderr");
  app.footer("Exit codes: 0 ok, 1 failure, 2 usage error, 3 bad input.");
}

int run_cli(CLI::App& app, const CommonOptions& common, int argc, char** argv,
            const std::function<void()>& body) {
  relaunch_with_huge_pages(argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 reports --help/--version as "errors" with exit code 0.
    int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  try {
    size_t threads = common.threads > 0 ? size_t(common.threads)
                                        : std::max(1u, std::thread::hardware_concurrency());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    body();
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const CLI::Error& e) {
    std::cerr << app.get_name() << ": usage error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << ": failure: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace ebcs
