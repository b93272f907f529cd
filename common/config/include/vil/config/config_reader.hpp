#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "vil/core/result.hpp"

namespace vil::config {

// Reads one YAML mapping with validation. Every key a component reads must
// be present (defaults live in the YAML files under deploy/config, not in
// code), have the right type and lie in its range; keys nobody read are
// reported as unknown. Problems are collected, not thrown, so a user sees
// every bad key at once; each message names the key path and the value.
// One key as a reader read and checked it: what the parameter tables are made of.
struct Parameter {
  std::string key;    // its path, "section.key" ("section.list[].key" for the items of a list)
  std::string range;  // "[min, max]", "{a, b}", "true | false", "" (any text)
  std::string value;  // as written in the file (a list's first item)
};

class ConfigReader {
 public:
  static core::Result<ConfigReader> from_file(const std::string& path);
  static ConfigReader from_string(const std::string& yaml_text, const std::string& origin);

  ConfigReader section(const std::string& key);
  double number(const std::string& key, double min, double max);
  std::int64_t integer(const std::string& key, std::int64_t min, std::int64_t max);
  bool flag(const std::string& key);
  std::string text(const std::string& key);
  std::string choice(const std::string& key, const std::set<std::string>& allowed);
  std::vector<std::string> text_list(const std::string& key);
  // A list of strings, each one of `allowed` ("key[i]" in messages).
  std::vector<std::string> choice_list(const std::string& key, const std::set<std::string>& allowed);
  // A list of integers, each within [min, max] ("key[i]" in messages).
  std::vector<std::int64_t> integer_list(const std::string& key, std::int64_t min, std::int64_t max);
  // A list of numbers, each within [min, max] ("key[i]" in messages).
  std::vector<double> number_list(const std::string& key, double min, double max);
  // A list of mappings, each read like a section ("key[i].field" in messages).
  std::vector<ConfigReader> section_list(const std::string& key);
  bool has(const std::string& key) const;
  // An optional key (for example a section present only in some deployments).
  std::optional<ConfigReader> optional_section(const std::string& key);

  // Records that `key`, read and in range, still cannot work (with another
  // key, say): "key 'path.key': message".
  void refuse(const std::string& key, const std::string& message);

  // Marks a key as known without reading it (a section another component owns).
  void skip(const std::string& key) { state_->read_keys.insert(key); }

  // Call after the last read: reports unread (unknown) keys, then every error.
  core::Status finish();

  const std::string& path() const { return state_->path; }
  // Every key read so far that was valid, in the order read.
  const std::vector<Parameter>& parameters() const { return shared_->parameters; }
  // The file (or the origin given to from_string) the messages name.
  const std::string& origin() const { return shared_->origin; }

 private:
  struct Shared {
    std::string origin;
    std::vector<std::string> errors;
    std::vector<Parameter> parameters;
  };
  // Copies of a reader share this state, so a section returned by value still
  // records which keys were read.
  struct State {
    YAML::Node node;
    std::string path;
    std::set<std::string> read_keys;
    std::vector<std::shared_ptr<State>> children;
  };
  ConfigReader(YAML::Node node, std::string path, std::shared_ptr<Shared> shared);
  static void collect_unknown_keys(const State& state, Shared& shared);

  std::optional<YAML::Node> fetch(const std::string& key, const char* expected);
  std::string key_path(const std::string& key) const;
  std::vector<std::string> list_items(const std::string& key, const char* expected);
  template <class T>
  std::vector<T> scalar_list(const std::string& key, T min, T max, const char* expected, const char* expected_list);
  void fail(const std::string& message);
  void note(const std::string& key, std::string range, std::string value);
  void set_range(const std::string& key, const std::string& range);

  std::shared_ptr<State> state_;
  std::shared_ptr<Shared> shared_;
};

// A path given on a command line: absolute, else relative to the working
// directory if it names a file there, else relative to `deploy_dir`.
std::string resolve_config_path(const std::string& path, const std::string& deploy_dir);

}  // namespace vil::config
