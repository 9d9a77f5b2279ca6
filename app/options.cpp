#include "app/options.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <iostream>

#include <systemc>

#include "tlm/config/json_fields.hpp"
#include "tlm/config/params_json.hpp"

namespace mrca::app {

using config::ConfigError;

std::string read_text_file(const std::string& option, const std::string& path) {
    std::error_code ec;
    if (path.empty()) throw UsageError(option + ": empty file name");
    if (std::filesystem::is_directory(path, ec)) throw UsageError(option + " " + path + ": is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw UsageError(option + " " + path + ": cannot read: " + std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw UsageError(option + " " + path + ": read error");
    return text.str();
}

golden::ControllerParams load_params(const std::string& policy_text, bool policy_explicit,
                                     const std::string* config_file) {
    const golden::Policy policy = config::policy_from_text(policy_text, "--policy");
    if (config_file == nullptr) return golden::default_params(policy);
    try {
        nlohmann::json j = config::parse_strict(read_text_file("--config", *config_file));
        if (policy_explicit && j.is_object()) j["policy"] = policy_text;
        return config::params_from_json(j, policy);
    } catch (const ConfigError& e) {
        throw UsageError("--config " + *config_file + ": " + e.what());
    }
}

system::ArchitectureConfig load_architecture(const std::string* arch_file, const golden::CordicParams& cordic) {
    if (arch_file == nullptr) return system::default_architecture(cordic);
    try {
        return system::architecture_from_json(config::parse_strict(read_text_file("--arch", *arch_file)), cordic);
    } catch (const ConfigError& e) {
        throw UsageError("--arch " + *arch_file + ": " + e.what());
    }
}

namespace {

// The default handler prints to stdout; ours prints the same one-line
// message to stderr and keeps the default's other actions (throw, stop, abort).
void stderr_handler(const sc_core::sc_report& report, const sc_core::sc_actions& actions) {
    if (actions & sc_core::SC_DISPLAY)
        std::cerr << sc_core::sc_report_compose_message(report) << "\n";
    sc_core::sc_report_handler::default_handler(report, actions & ~sc_core::SC_DISPLAY);
}

}  // namespace

std::vector<std::string> log_levels() { return {"error", "warning", "info", "debug"}; }

void apply_log_level(const std::string& level) {
    using sc_core::sc_report_handler;
    sc_report_handler::set_handler(stderr_handler);
    const bool info = level == "info" || level == "debug";
    const bool warning = info || level == "warning";
    sc_report_handler::set_actions(sc_core::SC_INFO, info ? sc_core::SC_DISPLAY : sc_core::SC_DO_NOTHING);
    sc_report_handler::set_actions(sc_core::SC_WARNING, warning ? sc_core::SC_DISPLAY : sc_core::SC_DO_NOTHING);
    sc_report_handler::set_verbosity_level(level == "debug" ? sc_core::SC_DEBUG : sc_core::SC_MEDIUM);
}

}  // namespace mrca::app
