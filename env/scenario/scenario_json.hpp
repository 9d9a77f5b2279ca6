// Scenario files: strict JSON in, JSON out (docs/scenario.md).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "env/scenario/scenario.hpp"

namespace mrca::scenario {

// Reads and validates. Every problem is a ScenarioError naming the field:
// unknown or missing fields, wrong types, and every rule of validate().
Scenario from_json(const nlohmann::json& doc);
// The same from text; bad JSON and keys given twice are errors too.
Scenario parse(const std::string& text);
// The same from a file; an unreadable file is an error naming the path.
Scenario load(const std::string& path);

// Every field, optional ones only when set; from_json(to_json(s)) == s.
nlohmann::json to_json(const Scenario& s);
// Pretty JSON with the fields in reading order (name first, robots last).
std::string to_text(const Scenario& s);
// Writes to_text(s) to `path`; throws ScenarioError if it cannot.
void save(const Scenario& s, const std::string& path);

}  // namespace mrca::scenario
