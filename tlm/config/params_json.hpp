// The accelerator's parameters (golden::ControllerParams) as JSON, for
// `--config PARAMS.json` and `--dump-config`. Layout, units and ranges:
// docs/config.md. Every value is a raw integer of its format (formats.hpp),
// so a dumped file reloads bit-exactly.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "tlm/config/json_fields.hpp"
#include "tlm/golden/robot_controller.hpp"

namespace mrca::config {

// Every parameter, in the documented order. cd.policy and vs.policy are not
// written: normalise() derives them from "policy"; neighbour_radius and
// max_neighbours only when they differ from "none"/"all" (the defaults).
nlohmann::ordered_json to_json(const golden::ControllerParams& p);

// Starts from golden::default_params(policy), where policy is the document's
// "policy" key if present, else default_policy; overrides the keys given;
// normalise()s. Throws ConfigError naming the field (prefixed by `path`, for
// a parameter object nested in a larger document) on an unknown key, a wrong
// type or a value outside its range.
golden::ControllerParams params_from_json(const nlohmann::json& j, golden::Policy default_policy,
                                          const std::string& path = "");

// Reads "neighbour_radius" ("none" or Q5.11 m in [0, 32767]) and
// "max_neighbours" ("all" or [1, 65535]) from f when present into n; throws
// ConfigError naming the field. `mrca eval nbr` reads them per input line too.
void read_neighbours(const Fields& f, golden::NeighbourSelectParams& n);

// Parses a policy name ("thesis" | "rvo"); throws ConfigError naming `field`.
golden::Policy policy_from_text(const std::string& text, const std::string& field);

}  // namespace mrca::config
