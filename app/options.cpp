#include "app/options.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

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

}  // namespace mrca::app
