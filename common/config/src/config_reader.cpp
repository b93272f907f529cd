#include "vil/config/config_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace vil::config {

namespace {

std::string scalar_text(const YAML::Node& node) {
  if (node.IsScalar()) {
    return node.Scalar();
  }
  if (node.IsSequence()) {
    return "a list";
  }
  if (node.IsMap()) {
    return "a mapping";
  }
  return "nothing";
}

}  // namespace

ConfigReader::ConfigReader(YAML::Node node, std::string path, std::shared_ptr<Shared> shared)
    : state_(std::make_shared<State>()), shared_(std::move(shared)) {
  state_->node = std::move(node);
  state_->path = std::move(path);
}

core::Result<ConfigReader> ConfigReader::from_file(const std::string& path) {
  try {
    YAML::Node root = YAML::LoadFile(path);
    auto shared = std::make_shared<Shared>();
    shared->origin = path;
    if (!root.IsMap()) {
      return core::make_error(path + ": the top level must be a mapping of keys");
    }
    return ConfigReader(root, "", shared);
  } catch (const YAML::BadFile&) {
    return core::make_error(path + ": cannot open the configuration file");
  } catch (const YAML::Exception& e) {
    return core::make_error(path + ": invalid YAML: " + e.what());
  }
}

ConfigReader ConfigReader::from_string(const std::string& yaml_text, const std::string& origin) {
  auto shared = std::make_shared<Shared>();
  shared->origin = origin;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    shared->errors.push_back(std::string("invalid YAML: ") + e.what());
  }
  ConfigReader reader(root, "", shared);
  if (shared->errors.empty() && !root.IsMap()) {
    reader.fail("the top level must be a mapping of keys");
  }
  return reader;
}

std::string ConfigReader::key_path(const std::string& key) const {
  return state_->path.empty() ? key : state_->path + "." + key;
}

void ConfigReader::refuse(const std::string& key, const std::string& message) {
  fail("key '" + key_path(key) + "': " + message);
}

void ConfigReader::fail(const std::string& message) {
  shared_->errors.push_back(message);
}

namespace {

// "a.list[3].key" -> "a.list[].key": the items of a list of mappings share their keys.
std::string item_path(const std::string& path) {
  std::string out;
  bool in_index = false;
  for (const char c : path) {
    if (c == '[') in_index = true;
    if (!in_index || c == '[' || c == ']') out += c;
    if (c == ']') in_index = false;
  }
  return out;
}

}  // namespace

void ConfigReader::set_range(const std::string& key, const std::string& range) {
  const std::string path = item_path(key_path(key));
  for (auto& p : shared_->parameters) {
    if (p.key == path) p.range = range;
  }
}

void ConfigReader::note(const std::string& key, std::string range, std::string value) {
  const std::string path = item_path(key_path(key));
  for (const auto& p : shared_->parameters) {
    if (p.key == path) return;  // another item of the same list
  }
  shared_->parameters.push_back(Parameter{path, std::move(range), std::move(value)});
}

namespace {

template <class T>
std::string range_text(T min, T max) {
  std::ostringstream os;
  os << "[" << min << ", " << max << "]";
  return os.str();
}

}  // namespace

bool ConfigReader::has(const std::string& key) const {
  return state_->node.IsMap() && state_->node[key];
}

std::optional<YAML::Node> ConfigReader::fetch(const std::string& key, const char* expected) {
  state_->read_keys.insert(key);
  if (!has(key)) {
    fail("missing key '" + key_path(key) + "' (expected " + expected + ")");
    return std::nullopt;
  }
  return state_->node[key];
}

ConfigReader ConfigReader::section(const std::string& key) {
  auto node = fetch(key, "a mapping");
  if (node && !node->IsMap()) {
    fail("key '" + key_path(key) + "': expected a mapping, got '" + scalar_text(*node) + "'");
    node.reset();
  }
  ConfigReader child(node ? *node : YAML::Node(YAML::NodeType::Map), key_path(key), shared_);
  state_->children.push_back(child.state_);
  return child;
}

std::optional<ConfigReader> ConfigReader::optional_section(const std::string& key) {
  if (!has(key)) {
    state_->read_keys.insert(key);
    return std::nullopt;
  }
  return section(key);
}

double ConfigReader::number(const std::string& key, double min, double max) {
  auto node = fetch(key, "a number");
  if (!node) {
    return min;
  }
  double value = 0.0;
  if (!node->IsScalar() || !YAML::convert<double>::decode(*node, value) || !std::isfinite(value)) {
    fail("key '" + key_path(key) + "': expected a number, got '" + scalar_text(*node) + "'");
    return min;
  }
  if (value < min || value > max) {
    std::ostringstream os;
    os << "key '" << key_path(key) << "': value " << node->Scalar() << " is out of range [" << min << ", " << max
       << "]";
    fail(os.str());
    return min;
  }
  note(key, range_text(min, max), node->Scalar());
  return value;
}

std::int64_t ConfigReader::integer(const std::string& key, std::int64_t min, std::int64_t max) {
  auto node = fetch(key, "an integer");
  if (!node) {
    return min;
  }
  std::int64_t value = 0;
  if (!node->IsScalar() || !YAML::convert<std::int64_t>::decode(*node, value)) {
    fail("key '" + key_path(key) + "': expected an integer, got '" + scalar_text(*node) + "'");
    return min;
  }
  if (value < min || value > max) {
    fail("key '" + key_path(key) + "': value " + node->Scalar() + " is out of range [" + std::to_string(min) + ", " +
         std::to_string(max) + "]");
    return min;
  }
  note(key, range_text(min, max), node->Scalar());
  return value;
}

bool ConfigReader::flag(const std::string& key) {
  auto node = fetch(key, "true or false");
  bool value = false;
  if (node && (!node->IsScalar() || !YAML::convert<bool>::decode(*node, value))) {
    fail("key '" + key_path(key) + "': expected true or false, got '" + scalar_text(*node) + "'");
  } else if (node) {
    note(key, "true | false", node->Scalar());
  }
  return value;
}

std::string ConfigReader::text(const std::string& key) {
  auto node = fetch(key, "a string");
  if (!node) {
    return {};
  }
  if (!node->IsScalar()) {
    fail("key '" + key_path(key) + "': expected a string, got " + scalar_text(*node));
    return {};
  }
  note(key, "", node->Scalar());
  return node->Scalar();
}

namespace {

std::string brace_list(const std::set<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) {
    list += (list.empty() ? "" : ", ") + a;
  }
  return "{" + list + "}";
}

}  // namespace

std::string ConfigReader::choice(const std::string& key, const std::set<std::string>& allowed) {
  const bool present = has(key);
  std::string value = text(key);
  if (present && allowed.count(value) == 0) {
    fail("key '" + key_path(key) + "': value '" + value + "' is not one of " + brace_list(allowed));
  } else if (present) {
    set_range(key, brace_list(allowed));
  }
  return value;
}

std::vector<std::string> ConfigReader::choice_list(const std::string& key, const std::set<std::string>& allowed) {
  std::vector<std::string> out;
  const bool present = has(key);
  const auto items = text_list(key);
  if (present) set_range(key, "each of " + brace_list(allowed));
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (allowed.count(items[i]) == 0) {
      fail("key '" + key_path(key) + "[" + std::to_string(i) + "]': value '" + items[i] + "' is not one of " +
           brace_list(allowed));
    } else {
      out.push_back(items[i]);
    }
  }
  return out;
}

namespace {

std::string list_text(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return "[" + out + "]";
}

}  // namespace

std::vector<std::string> ConfigReader::text_list(const std::string& key) {
  const bool present = has(key);
  auto items = list_items(key, "a list of strings");
  if (present) note(key, "", list_text(items));
  return items;
}

std::vector<std::string> ConfigReader::list_items(const std::string& key, const char* expected) {
  auto node = fetch(key, expected);
  std::vector<std::string> out;
  if (!node) {
    return out;
  }
  if (!node->IsSequence()) {
    fail("key '" + key_path(key) + "': expected " + expected + ", got '" + scalar_text(*node) + "'");
    return out;
  }
  for (std::size_t i = 0; i < node->size(); ++i) {
    const YAML::Node item = (*node)[i];
    if (!item.IsScalar()) {
      fail("key '" + key_path(key) + "[" + std::to_string(i) + "]': expected a string");
      continue;
    }
    out.push_back(item.Scalar());
  }
  return out;
}

template <class T>
std::vector<T> ConfigReader::scalar_list(const std::string& key, T min, T max, const char* expected,
                                         const char* expected_list) {
  std::vector<T> out;
  const bool present = has(key);
  const auto items = list_items(key, expected_list);
  if (present) note(key, "each in " + range_text(min, max), list_text(items));
  for (std::size_t i = 0; i < items.size(); ++i) {
    T value{};
    const std::string where = "key '" + key_path(key) + "[" + std::to_string(i) + "]': ";
    if (!YAML::convert<T>::decode(YAML::Node(items[i]), value) || !std::isfinite(static_cast<double>(value))) {
      fail(where + "expected " + expected + ", got '" + items[i] + "'");
    } else if (value < min || value > max) {
      std::ostringstream os;
      os << where << "value " << items[i] << " is out of range [" << min << ", " << max << "]";
      fail(os.str());
    } else {
      out.push_back(value);
    }
  }
  return out;
}

std::vector<std::int64_t> ConfigReader::integer_list(const std::string& key, std::int64_t min, std::int64_t max) {
  return scalar_list<std::int64_t>(key, min, max, "an integer", "a list of integers");
}

std::vector<double> ConfigReader::number_list(const std::string& key, double min, double max) {
  return scalar_list<double>(key, min, max, "a number", "a list of numbers");
}

std::vector<ConfigReader> ConfigReader::section_list(const std::string& key) {
  auto node = fetch(key, "a list of mappings");
  std::vector<ConfigReader> out;
  if (!node) {
    return out;
  }
  if (!node->IsSequence()) {
    fail("key '" + key_path(key) + "': expected a list of mappings, got '" + scalar_text(*node) + "'");
    return out;
  }
  for (std::size_t i = 0; i < node->size(); ++i) {
    const YAML::Node item = (*node)[i];
    const std::string item_path = key_path(key) + "[" + std::to_string(i) + "]";
    if (!item.IsMap()) {
      fail("key '" + item_path + "': expected a mapping");
      continue;
    }
    ConfigReader child(item, item_path, shared_);
    state_->children.push_back(child.state_);
    out.push_back(child);
  }
  return out;
}

void ConfigReader::collect_unknown_keys(const State& state, Shared& shared) {
  if (state.node.IsMap()) {
    for (const auto& kv : state.node) {
      if (!kv.first.IsScalar()) {  // YAML allows a list or mapping as a key; no configuration has one
        shared.errors.push_back("a key that is a list or mapping under '" +
                                (state.path.empty() ? "(top)" : state.path) + "'");
        continue;
      }
      const auto& key = kv.first.Scalar();
      if (state.read_keys.count(key) == 0) {
        shared.errors.push_back("unknown key '" + (state.path.empty() ? key : state.path + "." + key) + "'");
      }
    }
  }
  for (const auto& child : state.children) {
    collect_unknown_keys(*child, shared);
  }
}

core::Status ConfigReader::finish() {
  collect_unknown_keys(*state_, *shared_);
  if (shared_->errors.empty()) {
    return core::Ok{};
  }
  std::string message = shared_->origin + ": invalid configuration:";
  for (const auto& e : shared_->errors) {
    message += "\n  - " + e;
  }
  return core::make_error(message);
}

std::string resolve_config_path(const std::string& path, const std::string& deploy_dir) {
  if (path.empty() || path.front() == '/' || std::ifstream(path).good()) return path;
  return deploy_dir + "/" + path;
}

}  // namespace vil::config
