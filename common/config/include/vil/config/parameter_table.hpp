#pragma once

// A process's parameter table (name, unit, range, default, meaning), made
// from what its configuration reader read and checked and from the comments
// of its YAML file, so that the table cannot drift from the reader.

#include <map>
#include <string>
#include <vector>

#include "vil/config/config_reader.hpp"

namespace vil::config {

// The comment of each key of a YAML file of block mappings, by key path
// ("section.key"): the comment after its value, or else the comment lines
// right above it.
std::map<std::string, std::string> yaml_key_comments(const std::string& yaml_text);

// The unit a key's name carries ("_mps2" -> "m/s²"); "" when none.
std::string unit_of(const std::string& key);

// A Markdown table of `parameters`, their default the value read; a list
// item's key without a comment of its own shows the list's.
std::string parameter_table_markdown(const std::vector<Parameter>& parameters,
                                     const std::map<std::string, std::string>& comments);

// --print-parameters: the table of what `reader` read from the YAML file at
// `path`, with that file's comments, on stdout.
void print_parameter_table(const ConfigReader& reader, const std::string& path);

}  // namespace vil::config
