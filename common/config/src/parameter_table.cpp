#include "vil/config/parameter_table.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

namespace vil::config {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// The position of a line's comment ('#' outside quotes), or npos.
std::size_t comment_at(const std::string& line) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
      return i;
    }
  }
  return std::string::npos;
}

void add(std::string& to, const std::string& text) {
  if (text.empty()) return;
  to += (to.empty() ? "" : " ") + text;
}

}  // namespace

std::map<std::string, std::string> yaml_key_comments(const std::string& yaml_text) {
  std::map<std::string, std::string> out;
  std::vector<std::pair<std::size_t, std::string>> parents;  // indentation, key
  std::string above;                                         // comment lines right above the next key
  std::istringstream in(yaml_text);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t hash = comment_at(line);
    const std::string comment = hash == std::string::npos ? "" : trim(line.substr(hash + 1));
    const std::string body = trim(hash == std::string::npos ? line : line.substr(0, hash));
    if (body.empty()) {
      if (comment.empty()) above.clear();
      add(above, comment);
      continue;
    }
    const std::size_t colon = body.find(':');
    if (body.front() == '-' || colon == std::string::npos) continue;  // a list item, or a value's continuation
    const std::size_t indent = line.find_first_not_of(' ');
    while (!parents.empty() && parents.back().first >= indent) parents.pop_back();
    std::string path;
    for (const auto& p : parents) path += p.second + ".";
    const std::string key = body.substr(0, colon);
    path += key;
    if (trim(body.substr(colon + 1)).empty()) parents.emplace_back(indent, key);
    out[path] = comment.empty() ? above : comment;
    above.clear();
  }
  return out;
}

std::string unit_of(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> kSuffixes = {
      {"_j_per_s", "J/s"}, {"_per_kj", "1/kJ"}, {"_s_per_m", "s/m"}, {"_mps3", "m/s³"}, {"_mps2", "m/s²"},
      {"_mps", "m/s"},     {"_1pm", "1/m"},     {"_rad", "rad"},     {"_hz", "Hz"},     {"_nm", "N·m"},
      {"_kj", "kJ"},       {"_ns", "ns"},       {"_ms", "ms"},       {"_s", "s"},       {"_m", "m"},
      {"_j", "J"},         {"_w", "W"},         {"_percent", "%"}};
  for (const auto& [suffix, unit] : kSuffixes) {
    if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return unit;
    }
  }
  return {};
}

namespace {

std::string cell(std::string text) {
  for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2))
    text.replace(at, 1, "\\|");
  return text;
}

}  // namespace

std::string parameter_table_markdown(const std::vector<Parameter>& parameters,
                                     const std::map<std::string, std::string>& comments) {
  std::ostringstream out;
  out << "| key | unit | range | default | meaning |\n|---|---|---|---|---|\n";
  for (const auto& p : parameters) {
    auto it = comments.find(p.key);
    const auto item = p.key.find("[].");
    if ((it == comments.end() || it->second.empty()) && item != std::string::npos) {
      it = comments.find(p.key.substr(0, item));  // a list item's key: the list's comment
    }
    const std::string name = p.key.substr(p.key.rfind('.') == std::string::npos ? 0 : p.key.rfind('.') + 1);
    out << "| `" << p.key << "` | " << unit_of(name) << " | " << cell(p.range) << " | `" << cell(p.value) << "` | "
        << cell(it == comments.end() ? "" : it->second) << " |\n";
  }
  return out.str();
}

void print_parameter_table(const ConfigReader& reader, const std::string& path) {
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::fputs(parameter_table_markdown(reader.parameters(), yaml_key_comments(text)).c_str(), stdout);
}

}  // namespace vil::config
