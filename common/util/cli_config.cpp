// --config files on toml++ (Debian's libtomlplusplus-dev): the only file that includes it.
// CLI11's own TOML reader is a line scanner (it cuts a value at a '#' even inside quotes, splits
// unquoted values at spaces and takes malformed lines silently); toml++ reads TOML as written
// and says where a file is wrong. Every key keeps its line for the messages of cli_messages.cpp.
#include "common/util/cli_config.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include "common/util/cli.h"
#include "common/util/input_file.h"

namespace ebcs {

namespace {

// A number as the shortest text that reads back as the same double, so that a message quotes
// 1.1 as 1.1 and the option still gets the file's exact value.
std::string number_text_exact(double v) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// The texts CLI11 takes for a value: a string as it is, numbers and booleans as written, an
// array one text per element (an array of arrays or tables is no option's value).
void value_inputs(const toml::node& v, const std::string& file, const std::string& key,
                  std::vector<std::string>& out) {
  if (const auto* s = v.as_string()) {
    out.push_back(s->get());
  } else if (const auto* i = v.as_integer()) {
    out.push_back(std::to_string(i->get()));
  } else if (const auto* f = v.as_floating_point()) {
    out.push_back(number_text_exact(f->get()));
  } else if (const auto* b = v.as_boolean()) {
    out.push_back(b->get() ? "true" : "false");
  } else if (const auto* a = v.as_array()) {
    for (const toml::node& e : *a) {
      if (e.is_array() || e.is_table())
        throw CLI::ConfigError(file + ":" + std::to_string(e.source().begin.line) + ": key '" +
                               key + "': an array of arrays or tables is no option's value");
      value_inputs(e, file, key, out);
    }
  } else {  // dates and times: as TOML writes them
    std::ostringstream s;
    v.visit([&](const auto& n) { s << n; });
    out.push_back(s.str());
  }
}

void collect(const toml::table& table, std::vector<std::string>& parents, const std::string& file,
             std::vector<ConfigKey>& out) {
  for (auto&& [key, value] : table) {
    const int line = int(key.source().begin.line);
    if (const toml::table* sub = value.as_table()) {
      parents.push_back(std::string(key.str()));
      // A [section] header has the table's line; a dotted key's table, the key's.
      const int header = sub->source().begin.line ? int(sub->source().begin.line) : line;
      out.push_back({parents, "", header, {}});
      collect(*sub, parents, file, out);
      parents.pop_back();
      continue;
    }
    ConfigKey k{parents, std::string(key.str()), line, {}};
    value_inputs(value, file, k.fullname(), k.inputs);
    out.push_back(std::move(k));
  }
}

}  // namespace

std::string ConfigKey::fullname() const {
  std::string s;
  for (const std::string& p : parents) s += p + ".";
  return s + name;
}

std::vector<ConfigKey> parse_config_keys(const std::string& text, const std::string& file) {
  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view(file));
  } catch (const toml::parse_error& e) {
    const toml::source_position at = e.source().begin;
    throw CLI::ConfigError(file + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                           ": not valid TOML: " + std::string(e.description()));
  }
  std::vector<ConfigKey> keys;
  std::vector<std::string> parents;
  collect(root, parents, file, keys);
  // toml++ keeps a table's keys sorted by name; the messages and CLI11 want the file's order
  // (a table's header before its keys: stable on equal lines).
  std::stable_sort(keys.begin(), keys.end(),
                   [](const ConfigKey& a, const ConfigKey& b) { return a.line < b.line; });
  return keys;
}

std::vector<ConfigKey> read_config_keys(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  strip_utf8_bom(text);
  return parse_config_keys(text, file);
}

std::vector<CLI::ConfigItem> TomlConfig::from_config(std::istream& input) const {
  std::string text((std::istreambuf_iterator<char>(input)), std::istreambuf_iterator<char>());
  // An editor's UTF-8 byte order mark is no part of the first key's name.
  strip_utf8_bom(text);
  const std::string file = config_file_of(app_);
  std::vector<CLI::ConfigItem> items;
  // CLI11's protocol: a table is opened by an item named "++" and closed by one named "--"
  // (what selects and then runs a configurable subcommand), its keys between them.
  std::vector<std::vector<std::string>> open;
  auto close_to = [&](const std::vector<std::string>& parents) {
    while (!open.empty() &&
           !(open.back().size() <= parents.size() &&
             std::equal(open.back().begin(), open.back().end(), parents.begin()))) {
      CLI::ConfigItem end;
      end.parents = open.back();
      end.name = "--";
      items.push_back(end);
      open.pop_back();
    }
  };
  for (const ConfigKey& k : parse_config_keys(text, file)) {
    close_to(k.parents);
    CLI::ConfigItem item;
    item.parents = k.parents;
    if (k.name.empty()) {
      item.name = "++";
      open.push_back(k.parents);
    } else {
      item.name = k.name;
      item.inputs = k.inputs;
      if (paths_.count(find_option(item)))
        for (std::string& v : item.inputs) v = resolve_config_path(v, file);
    }
    items.push_back(std::move(item));
  }
  close_to({});
  return items;
}

std::string TomlConfig::to_config(const CLI::App* app, bool defaults, bool descriptions,
                                  std::string prefix) const {
  return CLI::ConfigTOML().to_config(app, defaults, descriptions, std::move(prefix));
}

// The option an item fills, looked up as CLI11 does (subcommand sections, then --name, -n, or
// a positional's name); nullptr if none.
const CLI::Option* TomlConfig::find_option(const CLI::ConfigItem& item) const {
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

std::string config_file_of(const CLI::App& app) {
  const CLI::Option* config = app.get_config_ptr();
  if (!config) return "";
  if (!config->results().empty()) return config->results().back();
  return config->get_default_str();
}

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

std::string resolve_config_path(const std::string& value, const std::string& config_file) {
  namespace fs = std::filesystem;
  if (value.empty() || fs::path(value).is_absolute()) return value;
  const fs::path folder = fs::weakly_canonical(fs::absolute(fs::path(config_file)).parent_path());
  return (folder / value).lexically_normal().string();
}

CLI::Option* path_option(CLI::App& app, CLI::Option* option) {
  auto config = std::dynamic_pointer_cast<TomlConfig>(app.get_config_formatter());
  if (!config) throw std::logic_error("path_option: call add_common_options on this app first");
  config->add_path(option);
  return option;
}

}  // namespace ebcs
