// The messages of run_cli for a refused command line (cli_messages.h): the nearest valid name
// for a misspelt option, subcommand or config key, and the file and line of a config value.
#include "common/util/cli_messages.h"

#include <algorithm>
#include <regex>
#include <string>
#include <vector>

#include "common/util/cli.h"
#include "common/util/cli_config.h"

namespace ebcs {

namespace {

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

}  // namespace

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

}  // namespace ebcs
