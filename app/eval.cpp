// `mrca eval BLOCK`: JSON Lines of raw integer inputs on stdin, one JSON line
// of raw integer outputs per input on stdout (docs/eval.md). Made for
// regressions and for other tools driving a block through a pipe, hence: one
// output line per input line, flushed at once; the first bad line stops the
// run with one error line naming it, and nothing is guessed.
#include <cerrno>
#include <cstring>
#include <functional>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "app/commands.hpp"
#include "app/eval_blocks.hpp"
#include "app/eval_rtl.hpp"
#include "app/eval_tlm.hpp"
#include "app/options.hpp"
#include "app/rtl_options.hpp"
#include "tlm/config/params_json.hpp"

namespace mrca::app {

using config::ConfigError;

namespace {

struct EvalOptions {
    std::string block;
    std::string impl = "golden";
    std::string rtl;  // --rtl LIST (--impl tlm, step)
    std::string trace_rtl;  // --trace-rtl FILE.fst (--impl rtl, or --impl tlm --rtl)
    std::string policy = "rvo";
    std::string config_file;
    bool dump_config = false;
    CLI::Option* policy_opt = nullptr;  // to tell an explicit --policy from the default
    CLI::Option* config_opt = nullptr;  // given, even as "", means a file must be read
    std::string arch_file, trace_file, log_level = "warning";
    CLI::Option* arch_opt = nullptr;
    CLI::Option* trace_opt = nullptr;
};

// The effective parameters: defaults of the policy, then the --config file;
// an explicit --policy wins over the file's "policy".
golden::ControllerParams load_params(const EvalOptions& o) {
    return app::load_params(o.policy, o.policy_opt->count() > 0, o.config_opt->count() > 0 ? &o.config_file : nullptr);
}

const Block& choose_block(const EvalOptions& o) {
    if (o.impl == "rtl" && o.block != "step" && !RtlBlockRunner::supports(o.block))
        throw UsageError("--impl rtl: not available for '" + o.block + "' (um, cd, cordic, vs, step, nbr)");
    if (o.impl == "tlm" && o.block != "step")
        throw UsageError("--impl tlm: available for 'step' (the timed blocks compute through the golden model; "
                         "their timing is in 'mrca accel')");
    if (o.impl == "rtl" && o.block != "step" && o.trace_opt->count() > 0)
        throw UsageError("--trace needs --impl tlm (or step)");
    if (o.impl == "golden" && (o.arch_opt->count() > 0 || o.trace_opt->count() > 0))
        throw UsageError("--arch and --trace need --impl tlm (or --arch with --impl rtl)");
    const Block* b = find_block(o.block);
    if (b == nullptr) throw UsageError("unknown BLOCK '" + o.block + "'");  // CLI11 checks it first
    return *b;
}

bool blank(const std::string& line) { return line.find_first_not_of(" \t\r\n") == std::string::npos; }

// The line loop. Returns the exit code.
int run_lines(const std::function<std::string(const nlohmann::json&)>& eval) {
    std::string line;
    for (std::size_t number = 1; std::getline(std::cin, line); ++number) {
        if (blank(line)) continue;
        std::string out;
        try {
            out = eval(config::parse_strict(line));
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
            throw UsageError("BLOCK is required (one of um, cd, cordic, vs, step, nbr)");
        }
        const golden::ControllerParams params = load_params(o);
        if (o.dump_config) {
            std::cout << config::to_json(params).dump(2) << std::endl;
            return kExitOk;
        }
        const Block& block = choose_block(o);
        apply_log_level(o.log_level);
        if (!o.rtl.empty() && o.impl != "tlm") throw UsageError("--rtl needs --impl tlm (step)");
        if (o.impl == "golden") return run_lines([&](const nlohmann::json& j) { return block.golden(j, params); });
        if (o.impl == "rtl" && o.block == "step") {
            // The whole accelerator as Verilated RTL: every block, wired by the TLM interconnect.
            const system::ArchitectureConfig arch =
                load_architecture(o.arch_opt->count() > 0 ? &o.arch_file : nullptr, params.cordic);
            RtlSwap swap;
            try {
                swap = load_rtl_swap("all", o.trace_rtl, arch, params);
            } catch (const UsageError& e) {
                throw UsageError(std::string("--impl rtl (step: every block, as --impl tlm --rtl all): ") + e.what());
            }
            TimedStepRunner runner(params, arch, swap.factories());
            const int rc = run_lines([&](const nlohmann::json& j) { return runner.eval(j); });
            if (!o.trace_file.empty()) runner.trace().write(o.trace_file);
            return rc;
        }
        if (o.impl == "rtl") {
            const std::shared_ptr<rtl::RtlWaveforms> waves = load_waveforms(o.trace_rtl);
            RtlBlockRunner rtl(o.block, params,
                               load_architecture(o.arch_opt->count() > 0 ? &o.arch_file : nullptr, params.cordic),
                               waves.get());
            return run_lines([&](const nlohmann::json& j) { return rtl.eval(j); });
        }
        if (!o.trace_rtl.empty() && o.impl != "tlm") throw UsageError("--trace-rtl needs --impl rtl, or --impl tlm --rtl");
        const system::ArchitectureConfig arch =
            load_architecture(o.arch_opt->count() > 0 ? &o.arch_file : nullptr, params.cordic);
        const RtlSwap swap = load_rtl_swap(o.rtl, o.trace_rtl, arch, params);
        TimedStepRunner runner(params, arch, swap.factories());
        const int rc = run_lines([&](const nlohmann::json& j) { return runner.eval(j); });
        if (!o.trace_file.empty()) runner.trace().write(o.trace_file);
        return rc;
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
    sub->add_option("--impl", o->impl, "Implementation: golden, tlm (the timed model; step only, adds cycles) or rtl (the Verilated RTL, adds cycles; step: every block, as --impl tlm --rtl all)")
        ->check(CLI::IsMember({"golden", "tlm", "rtl"}))
        ->capture_default_str();
    o->policy_opt = sub->add_option("--policy", o->policy, "Collision-avoidance policy (sets the defaults)")
                        ->check(CLI::IsMember({"thesis", "rvo"}))
                        ->capture_default_str();
    o->config_opt =
        sub->add_option("--config", o->config_file, "Parameter file (JSON, docs/config.md); --policy overrides its policy")
            ->type_name("FILE");
    sub->add_flag("--dump-config", o->dump_config, "Print the effective parameters as JSON and exit");
    o->arch_opt = sub->add_option("--arch", o->arch_file, "Architecture file (JSON, docs/timing.md); --impl tlm or rtl")
                      ->type_name("FILE");
    sub->add_option("--log-level", o->log_level, "SystemC report level on stderr (--impl tlm)")
        ->check(CLI::IsMember(log_levels()))
        ->capture_default_str();
    sub->add_option("--trace-rtl", o->trace_rtl,
                    "Waveforms of the Verilated blocks (--impl rtl, or --impl tlm --rtl): one FST per unit, FILE's "
                    "stem + '.' + instance + '.fst'")
        ->type_name("FILE.fst");
    sub->add_option("--rtl", o->rtl, "With --impl tlm: blocks of the timed step run as their RTL twins (" + rtl_names_text() +
                        "; as mrca run --rtl)")
        ->type_name("LIST");
    o->trace_opt = sub->add_option("--trace", o->trace_file, "Write a Perfetto trace of the transactions; --impl tlm")
                       ->type_name("FILE");
    sub->footer(blocks_help() +
                "\nOutput flags are JSON true/false. A bad input line stops the run: one line on stderr,\n"
                "'mrca eval: line N: FIELD: problem', exit code 2; earlier outputs stay written.\n"
                "Example: echo '{\"x\":4096,\"y\":6144,\"vx\":819,\"vy\":819,\"ax\":20,\"ay\":20,\"t\":1}' | "
                "mrca eval um --policy thesis\n");
    return {sub, [o] { return run_eval(*o); }};
}

}  // namespace mrca::app
