#include "common/util/cli.h"

#include <sys/stat.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/util/errors.h"
#include "common/util/huge_pages.h"
#include "common/util/input_file.h"
#include "common/util/progress.h"
#include "common/util/resources.h"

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
    // An editor's UTF-8 byte order mark would otherwise be part of the first key's name.
    std::string text((std::istreambuf_iterator<char>(input)), std::istreambuf_iterator<char>());
    strip_utf8_bom(text);
    std::istringstream stripped(text);
    std::vector<CLI::ConfigItem> items = CLI::ConfigTOML::from_config(stripped);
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

// One `key = value` of a config file, where it is, and the section it is in (CLI11's TOML
// rules: [a.b] sections and dotted keys name subcommands).
struct ConfigKey {
  std::vector<std::string> parents;
  std::string name;
  int line = 0;
  std::string fullname() const {
    std::string s;
    for (const std::string& p : parents) s += p + ".";
    return s + name;
  }
};

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::string unquote(std::string s) {
  s = trim(s);
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    return s.substr(1, s.size() - 2);
  return s;
}

std::vector<std::string> split_dots(const std::string& s) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  std::string part;
  while (std::getline(in, part, '.')) parts.push_back(unquote(part));
  return parts;
}

// The keys of a config file, with their lines and the section header lines (name "" then).
std::vector<ConfigKey> read_config_keys(const std::string& file) {
  std::vector<ConfigKey> keys;
  std::ifstream in(file);
  std::string raw;
  std::vector<std::string> section;
  int line = 0;
  bool in_array = false;  // inside a value that spans lines ([ ... ])
  while (std::getline(in, raw)) {
    ++line;
    if (line == 1) strip_utf8_bom(raw);
    const std::string t = trim(raw);
    if (in_array) {
      if (t.find(']') != std::string::npos) in_array = false;
      continue;
    }
    if (t.empty() || t[0] == '#' || t[0] == ';') continue;
    if (t[0] == '[') {
      std::string name = t.substr(t.find_first_not_of('['));
      name = name.substr(0, name.find(']'));
      section = split_dots(trim(name));
      keys.push_back({section, "", line});
      continue;
    }
    const size_t eq = t.find('=');
    if (eq == std::string::npos) continue;
    ConfigKey k;
    k.parents = section;
    std::vector<std::string> parts = split_dots(trim(t.substr(0, eq)));
    if (parts.empty()) continue;
    k.name = parts.back();
    k.parents.insert(k.parents.end(), parts.begin(), parts.end() - 1);
    k.line = line;
    keys.push_back(k);
    const std::string value = trim(t.substr(eq + 1));
    if (!value.empty() && value[0] == '[' && value.find(']') == std::string::npos) in_array = true;
  }
  return keys;
}

// The config file the parse read, or "".
std::string config_file_of(const CLI::App& app) {
  const CLI::Option* config = app.get_config_ptr();
  if (!config || config->results().empty()) return "";
  return config->results().back();
}

// Names a config key may use for the options of `app` (long names without dashes, short
// names and positional names), and its subcommands' names.
std::vector<std::string> config_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options()) {
    if (o == app.get_config_ptr() || o == app.get_help_ptr() || o == app.get_help_all_ptr() ||
        o == app.get_version_ptr())
      continue;
    for (const std::string& l : o->get_lnames()) names.push_back(l);
    if (o->get_lnames().empty() && !o->get_name().empty()) names.push_back(o->get_name());
  }
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  return names;
}

const CLI::App* find_subcommand(const CLI::App& app, const std::string& name) {
  for (const CLI::App* sub : app.get_subcommands({}))
    if (sub->check_name(name)) return sub;
  return nullptr;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& choices,
                         const std::string& prefix, const std::string& suffix) {
  const std::string n = nearest(word, choices);
  return n.empty() ? "" : " (did you mean " + prefix + n + suffix + "?)";
}

// "FILE:LINE: unknown key 'x' (did you mean 'y'?)" for a key CLI11 could not place.
std::string explain_config_key(const CLI::App& app, const std::string& file,
                               const std::string& fullname, bool not_configurable) {
  const std::vector<ConfigKey> keys = read_config_keys(file);
  const ConfigKey* key = nullptr;
  // CLI11 names a section it cannot place "<section>.++" (its opening marker).
  const bool section =
      fullname.size() > 3 && (fullname.compare(fullname.size() - 3, 3, ".++") == 0 ||
                              fullname.compare(fullname.size() - 3, 3, ".--") == 0);
  const std::string wanted = section ? fullname.substr(0, fullname.size() - 3) : fullname;
  for (const ConfigKey& k : keys) {
    std::string joined;
    for (size_t i = 0; i < k.parents.size(); ++i) joined += (i ? "." : "") + k.parents[i];
    if (section ? (k.name.empty() && joined == wanted)
                : (!k.name.empty() && k.fullname() == wanted)) {
      key = &k;
      break;
    }
  }
  if (!key) return file + ": unknown key '" + fullname + "'";
  const std::string where = file + ":" + std::to_string(key->line) + ": ";
  if (not_configurable)
    return where + "key '" + key->fullname() + "': this option cannot be set in a config file";
  // Walk the sections; the first one that is not a subcommand is the problem.
  const CLI::App* a = &app;
  for (size_t i = 0; i < key->parents.size(); ++i) {
    const CLI::App* sub = find_subcommand(*a, key->parents[i]);
    if (!sub) {
      std::vector<std::string> subs;
      for (const CLI::App* s : a->get_subcommands({})) subs.push_back(s->get_name());
      int line = key->line;
      for (const ConfigKey& k : keys)  // the section header, if the section came from one
        if (k.name.empty() && k.parents.size() > i && k.parents[i] == key->parents[i] &&
            k.line <= key->line)
          line = k.line;
      return file + ":" + std::to_string(line) + ": unknown section '" + key->parents[i] + "'" +
             (subs.empty() ? std::string(" (this program has no sections)")
                           : did_you_mean(key->parents[i], subs, "'", "'"));
    }
    a = sub;
  }
  return where + "unknown key '" + key->name + "'" +
         did_you_mean(key->name, config_names(*a), "'", "'");
}

// Every option of `app` and of its subcommands.
void all_options(const CLI::App& app, std::vector<const CLI::Option*>& out) {
  for (const CLI::Option* o : app.get_options()) out.push_back(o);
  for (const CLI::App* sub : app.get_subcommands({})) all_options(*sub, out);
}

bool given_on_command_line(const CLI::Option& o, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string t = argv[i];
    for (const std::string& l : o.get_lnames())
      if (t == "--" + l || t.rfind("--" + l + "=", 0) == 0) return true;
    for (const std::string& s : o.get_snames())
      if (t.size() >= 2 && t[0] == '-' && t[1] != '-' && t.substr(1, s.size()) == s) return true;
  }
  return false;
}

// If `message` is about an option whose value came from the config file, says where.
std::string locate_config_value(const CLI::App& app, const std::string& message, int argc,
                                char** argv) {
  const std::string file = config_file_of(app);
  if (file.empty()) return message;
  std::smatch m;
  if (!std::regex_search(message, m, std::regex("--[A-Za-z0-9][A-Za-z0-9_-]*"))) return message;
  const std::string name = m.str().substr(2);
  std::vector<const CLI::Option*> options;
  all_options(app, options);
  for (const CLI::Option* o : options) {
    const auto& l = o->get_lnames();
    if (std::find(l.begin(), l.end(), name) == l.end()) continue;
    if (given_on_command_line(*o, argc, argv)) return message;
    for (const ConfigKey& k : read_config_keys(file)) {
      bool names_it = std::find(l.begin(), l.end(), k.name) != l.end();
      for (const std::string& s : o->get_snames()) names_it = names_it || k.name == s;
      if (names_it)
        return file + ":" + std::to_string(k.line) + ": key '" + k.fullname() + "': " + message;
    }
  }
  return message;
}

// An unknown command-line option or argument, with the nearest valid one.
std::string explain_extras(const CLI::App& app, const CLI::ParseError& e) {
  std::vector<std::string> extras = app.remaining(true);
  std::vector<std::string> flags;
  std::vector<const CLI::Option*> options;
  all_options(app, options);
  for (const CLI::Option* o : options) {
    for (const std::string& l : o->get_lnames()) flags.push_back("--" + l);
    for (const std::string& s : o->get_snames()) flags.push_back("-" + s);
  }
  std::vector<std::string> subs;
  for (const CLI::App* s : app.get_subcommands({})) subs.push_back(s->get_name());
  std::vector<std::string> parts;
  for (const std::string& x : extras)
    if (x.size() > 1 && x[0] == '-') {
      const std::string flag = x.substr(0, x.find('='));
      if (std::find(flags.begin(), flags.end(), flag) != flags.end()) continue;  // known, misplaced
      parts.push_back("unknown option " + flag + did_you_mean(flag, flags, "", ""));
    }
  if (parts.empty())
    for (const std::string& x : extras)
      if (x.empty() || x[0] != '-') {  // the first one: later ones are often its values
        parts.push_back("unexpected argument '" + x + "'" + did_you_mean(x, subs, "", ""));
        break;
      }
  if (parts.empty()) return e.what();
  std::string s = parts[0];
  for (size_t i = 1; i < parts.size(); ++i) s += "; " + parts[i];
  return s;
}

// The value of --config on the command line ("--config FILE" or "--config=FILE"), or "".
std::string config_argument(int argc, char** argv) {
  std::string file;
  for (int i = 1; i < argc; ++i) {
    const std::string t = argv[i];
    if (t == "--") break;
    if (t == "--config" && i + 1 < argc)
      file = argv[++i];
    else if (t.rfind("--config=", 0) == 0)
      file = t.substr(9);
  }
  return file;
}

// The message for a command line CLI11 refused.
std::string explain_parse_error(const CLI::App& app, const CLI::ParseError& e, int argc,
                                char** argv) {
  std::string what = e.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) return explain_extras(app, e);
  // A misspelt subcommand reads as a missing one plus an unexpected argument.
  if (dynamic_cast<const CLI::RequiredError*>(&e) && !app.remaining(true).empty())
    return explain_extras(app, e);
  if (dynamic_cast<const CLI::ConfigError*>(&e)) {
    const std::string file = config_file_of(app);
    const std::string extras = "INI was not able to parse ";
    const std::string not_conf = ": This option is not allowed in a configuration file";
    if (!file.empty() && what.rfind(extras, 0) == 0)
      return explain_config_key(app, file, what.substr(extras.size()), false);
    if (!file.empty() && what.size() > not_conf.size() &&
        what.compare(what.size() - not_conf.size(), not_conf.size(), not_conf) == 0)
      return explain_config_key(app, file, what.substr(0, what.size() - not_conf.size()), true);
    return what;
  }
  // number_option's messages come as "--nu: must be ..."; drop CLI11's colon.
  what = std::regex_replace(what, std::regex("^(-[^ :]+): must be "), "$1 must be ");
  return locate_config_value(app, what, argc, argv);
}

}  // namespace

CLI::Option* number_option(CLI::Option* option, const NumberRange& range) {
  option->check(CLI::Validator(
      [range](std::string& value) -> std::string {
        const std::string t = trim(value);
        char* end = nullptr;
        const double v = t.empty() ? 0 : std::strtod(t.c_str(), &end);
        if (!t.empty() && end && *end == '\0' && range.contains(v)) return "";
        // run_cli turns "--nu: must be ..." into "--nu must be ...".
        const std::string m = range_message("", range, value);
        return m.substr(1);
      },
      range.describe(), ""));
  return option;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  // Optimal string alignment: Levenshtein plus swaps of adjacent characters.
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

std::string nearest(const std::string& word, const std::vector<std::string>& choices) {
  std::string best;
  size_t best_d = std::string::npos;
  for (const std::string& c : choices) {
    const size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  // A likely typo: at most 2 edits, or a third of the word for long names.
  const size_t limit = std::max<size_t>(2, word.size() / 3);
  return best_d <= limit && best_d < word.size() ? best : "";
}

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
  number_option(app.add_option("--threads", common.threads, "Worker threads (0 = all cores)"),
                NumberRange::at_least(0).integer());
  app.add_flag("--quiet,-q", common.quiet,
               "No progress, notes or warnings on stderr (results still go to stdout; errors "
               "are always reported)");
  app.footer(
      "Exit codes: 0 ok, 1 failure, 2 usage error, 3 bad input, 4 a broken lower bound "
      "(ebcs-verify, ebcs-synthesize --verify).");
}

int run_cli(CLI::App& app, const CommonOptions& common, int argc, char** argv,
            const std::function<void()>& body) {
  relaunch_with_huge_pages(argv);
  try {
    // CLI11 opens the --config file itself; a folder or a FIFO must be refused before that
    // (a FIFO would block the parse). A missing file is left to CLI11's own message.
    const std::string config = config_argument(argc, argv);
    struct stat st {};
    if (!config.empty() && ::stat(config.c_str(), &st) == 0)
      check_input_file(config, "config file");
  } catch (const InputError& e) {
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 reports --help/--version as "errors" with exit code 0.
    if (e.get_exit_code() == 0) return app.exit(e) == 0 ? kExitOk : kExitUsage;
    std::cerr << app.get_name() << ": usage error: " << explain_parse_error(app, e, argc, argv)
              << "\nRun with --help for more information.\n";
    return kExitUsage;
  }
  try {
    // Never more workers than the cores this process may use: TBB sets up per-thread state up
    // to the limit, so --threads 100000000 would take gigabytes and gain nothing. The files
    // record the threads actually used (active_value of this limit).
    const size_t cores =
        std::min<size_t>(available_cores(), size_t(tbb::info::default_concurrency()));
    size_t threads = common.threads > 0 ? size_t(common.threads) : cores;
    if (threads > cores) {
      warn(common.quiet, "--threads " + std::to_string(common.threads) + " is more than the " +
                             std::to_string(cores) + " core(s) this process may use; using " +
                             std::to_string(cores));
      threads = cores;
    }
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    body();
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const UsageError& e) {
    std::cerr << app.get_name() << ": usage error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const CLI::Error& e) {
    std::cerr << app.get_name() << ": usage error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << ": failure: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace ebcs
