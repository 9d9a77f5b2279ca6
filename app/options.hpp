// Options shared by the subcommands: reading the parameter file (--config),
// the architecture file (--arch) and the policy, with one-line errors that
// name the option and the field.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "tlm/golden/robot_controller.hpp"
#include "tlm/system/architecture.hpp"

namespace mrca::app {

// A usage or configuration problem: reported as "mrca COMMAND: MESSAGE", exit 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The whole file; `option` names it in errors ("--config x.json: cannot read: ...").
std::string read_text_file(const std::string& option, const std::string& path);

// Defaults of the policy, then the parameter file if one is given (config_file
// non-null); an explicit --policy wins over the file's "policy".
golden::ControllerParams load_params(const std::string& policy, bool policy_explicit, const std::string* config_file);

// The default architecture (the thesis' parallel one), or the file's.
system::ArchitectureConfig load_architecture(const std::string* arch_file, const golden::CordicParams& cordic);

// SystemC's reports (SC_REPORT_*) go to stderr, filtered by level: error,
// warning (default), info, debug. stdout stays for the commands' JSON.
void apply_log_level(const std::string& level);
// The names, for CLI11's check.
std::vector<std::string> log_levels();

}  // namespace mrca::app
