// `mrca eval BLOCK`: JSON Lines of raw integer inputs on stdin, one JSON line
// of raw integer outputs per input on stdout (docs/eval.md). Made for
// regressions and for other tools driving a block through a pipe, hence: one
// output line per input line, flushed at once; the first bad line stops the
// run with one error line naming it, and nothing is guessed.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "app/commands.hpp"
#include "app/eval_blocks.hpp"
#include "tlm/config/params_json.hpp"

namespace mrca::app {

using config::ConfigError;

namespace {

struct EvalOptions {
    std::string block;
    std::string impl = "golden";
    std::string policy = "rvo";
    std::string config_file;
    bool dump_config = false;
    CLI::Option* policy_opt = nullptr;  // to tell an explicit --policy from the default
    CLI::Option* config_opt = nullptr;  // given, even as "", means a file must be read
};

// A usage or configuration problem: reported as "mrca eval: MESSAGE".
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

std::string read_file(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw UsageError("--config " + path + ": is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw UsageError("--config " + path + ": cannot read: " + std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw UsageError("--config " + path + ": read error");
    return text.str();
}

// The effective parameters: defaults of the policy, then the --config file;
// an explicit --policy wins over the file's "policy".
golden::ControllerParams load_params(const EvalOptions& o) {
    const bool explicit_policy = o.policy_opt->count() > 0;
    const golden::Policy policy = config::policy_from_text(o.policy, "--policy");
    if (o.config_opt->count() == 0) return golden::default_params(policy);
    try {
        nlohmann::json j = config::parse_strict(read_file(o.config_file));
        if (explicit_policy && j.is_object()) j["policy"] = o.policy;
        return config::params_from_json(j, policy);
    } catch (const ConfigError& e) {
        throw UsageError("--config " + o.config_file + ": " + e.what());
    }
}

const Block& choose_block(const EvalOptions& o) {
    if (o.impl != "golden") {
        throw UsageError("--impl " + o.impl +
                         ": not available in this build (only golden; the timed model and RTL come later)");
    }
    const Block* b = find_block(o.block);
    if (b == nullptr) throw UsageError("unknown BLOCK '" + o.block + "'");  // CLI11 checks it first
    return *b;
}

bool blank(const std::string& line) { return line.find_first_not_of(" \t\r\n") == std::string::npos; }

// The line loop. Returns the exit code.
int run_lines(const Block& block, const golden::ControllerParams& p) {
    std::string line;
    for (std::size_t number = 1; std::getline(std::cin, line); ++number) {
        if (blank(line)) continue;
        std::string out;
        try {
            out = block.golden(config::parse_strict(line), p);
        } catch (const ConfigError& e) {
            std::cerr << "mrca eval: line " << number << ": " << e.what() << "\n";
            return kExitBadInput;
        }
        // Flushed per line so that a tool can drive a block interactively.
        std::cout << out << '\n' << std::flush;
    }
    return kExitOk;
}

int run_eval(const EvalOptions& o) {
    try {
        if (o.block.empty() && !o.dump_config) {
            throw UsageError("BLOCK is required (one of um, cd, cordic, vs, step)");
        }
        const golden::ControllerParams params = load_params(o);
        if (o.dump_config) {
            std::cout << config::to_json(params).dump(2) << std::endl;
            return kExitOk;
        }
        return run_lines(choose_block(o), params);
    } catch (const UsageError& e) {
        std::cerr << "mrca eval: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const ConfigError& e) {
        std::cerr << "mrca eval: " << e.what() << "\n";
        return kExitBadInput;
    }
}

}  // namespace

Command add_eval_command(CLI::App& app) {
    auto o = std::make_shared<EvalOptions>();
    CLI::App* sub = app.add_subcommand(
        "eval", "Evaluate one block on JSON Lines of raw integer inputs (stdin -> stdout, one line each)");
    sub->add_option("BLOCK", o->block, "Block to evaluate")->check(CLI::IsMember(block_names()));
    sub->add_option("--impl", o->impl, "Implementation: golden (tlm and rtl are not in this build yet)")
        ->check(CLI::IsMember({"golden", "tlm", "rtl"}))
        ->capture_default_str();
    o->policy_opt = sub->add_option("--policy", o->policy, "Collision-avoidance policy (sets the defaults)")
                        ->check(CLI::IsMember({"thesis", "rvo"}))
                        ->capture_default_str();
    o->config_opt =
        sub->add_option("--config", o->config_file, "Parameter file (JSON, docs/config.md); --policy overrides its policy")
            ->type_name("FILE");
    sub->add_flag("--dump-config", o->dump_config, "Print the effective parameters as JSON and exit");
    sub->footer(blocks_help() +
                "\nOutput flags are JSON true/false. A bad input line stops the run: one line on stderr,\n"
                "'mrca eval: line N: FIELD: problem', exit code 2; earlier outputs stay written.\n"
                "Example: echo '{\"x\":4096,\"y\":6144,\"vx\":819,\"vy\":819,\"ax\":20,\"ay\":20,\"t\":1}' | "
                "mrca eval um --policy thesis\n");
    return {sub, [o] { return run_eval(*o); }};
}

}  // namespace mrca::app
