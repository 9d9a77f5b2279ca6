// `mrca accel --states FILE.jsonl`: replays a recorded sequence of control
// steps through the timed accelerator, without the world, so that an
// architecture can be studied on its own. Each line is a `step` input (the
// format of `mrca eval step`); steps are issued one control period apart (a
// step still running then makes the next one wait: a deadline miss). Prints
// one JSON line per step (commands, cycles) and finally the latency report;
// --out DIR also writes report.json, config.json (every effective
// parameter) and trace.json (Perfetto).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "app/commands.hpp"
#include "app/eval_blocks.hpp"
#include "app/options.hpp"
#include "app/rtl_options.hpp"
#include "tlm/config/json_fields.hpp"
#include "tlm/config/params_json.hpp"
#include "tlm/system/accelerator_report.hpp"
#include "tlm/system/timed_session.hpp"

namespace mrca::app {

namespace {

struct AccelOptions {
    std::string states_file, arch_file, config_file, policy = "rvo", out_dir;
    double period_s = 0.1;
    std::string log_level = "warning";
    std::string rtl;  // --rtl LIST
    std::string trace_rtl;  // --trace-rtl FILE.fst
    bool check = false;     // --check: validate and print the effective configuration only
    bool beat_level = false;  // --beat-level: private pools beat by beat too
    CLI::Option* policy_opt = nullptr;
    CLI::Option* config_opt = nullptr;
    CLI::Option* arch_opt = nullptr;
};

std::vector<std::vector<golden::RobotState>> read_states(const std::string& path) {
    std::istringstream in(read_text_file("--states", path));
    std::vector<std::vector<golden::RobotState>> steps;
    std::string line;
    for (std::size_t number = 1; std::getline(in, line); ++number) {
        if (line.find_first_not_of(" \t\r\n") == std::string::npos) continue;
        try {
            steps.push_back(step_input(config::parse_strict(line)));
        } catch (const config::ConfigError& e) {
            throw UsageError("--states " + path + ": line " + std::to_string(number) + ": " + e.what());
        }
        if (steps.back().size() != steps.front().size())
            throw UsageError("--states " + path + ": line " + std::to_string(number) + ": robots: " +
                             std::to_string(steps.back().size()) + " robots, the first step has " +
                             std::to_string(steps.front().size()));
    }
    if (steps.empty()) throw UsageError("--states " + path + ": no steps");
    return steps;
}

void write_json(const std::filesystem::path& path, const nlohmann::ordered_json& j) {
    std::ofstream out(path);
    out << j.dump(2) << "\n";
    if (!out) throw UsageError(path.string() + ": cannot write");
}

int run_accel(const AccelOptions& o) {
    try {
        apply_log_level(o.log_level);
        const golden::ControllerParams params =
            load_params(o.policy, o.policy_opt->count() > 0, o.config_opt->count() > 0 ? &o.config_file : nullptr);
        const system::ArchitectureConfig arch =
            load_architecture(o.arch_opt->count() > 0 ? &o.arch_file : nullptr, params.cordic);
        if (!(o.period_s > 0.0) || o.period_s > 3600.0) throw UsageError("--period: expected (0, 3600] s");
        const RtlSwap swap = load_rtl_swap(o.rtl, o.trace_rtl, arch, params);
        const auto steps = read_states(o.states_file);
        swap.check_robots(steps.front().size());
        if (o.check) {
            std::cout << nlohmann::ordered_json{{"robots", steps.front().size()}, {"steps", steps.size()},
                                                {"accelerator", config::to_json(params)},
                                                {"architecture", system::to_json(arch)}}
                             .dump()
                      << std::endl;
            return kExitOk;
        }

        system::TraceRecorder trace;
        system::UnitFactories units = swap.factories();
        units.beat_level = o.beat_level;
        system::TimedSession session(steps.front().size(), params, arch, o.out_dir.empty() ? nullptr : &trace,
                                     "accelerator", units);
        const sc_core::sc_time period(o.period_s, sc_core::SC_SEC);
        uint64_t deadline_misses = 0, failed = 0;
        for (std::size_t k = 0; k < steps.size(); ++k) {
            const system::StepOutcome r = session.step_at(steps[k], period * static_cast<double>(k));
            if (!r.ok) {
                ++failed;
                std::cout << nlohmann::ordered_json{{"step", k}, {"error", "step did not complete (watchdog)"}}.dump()
                          << "\n";
                continue;
            }
            // Late: answered after the next period began, or issued late.
            if (r.answered > period * static_cast<double>(k + 1)) ++deadline_misses;
            nlohmann::ordered_json line;
            line["step"] = k;
            line["cycles"] = r.latency_cycles;
            const nlohmann::ordered_json out = step_output(r.result);
            line["commands"] = out["commands"];
            line["counters"] = out["counters"];
            std::cout << line.dump() << "\n";
        }
        nlohmann::ordered_json report = system::latency_report(session.accelerator());
        report["deadline_misses"] = deadline_misses;
        report["failed_steps"] = failed;
        report["control_period_s"] = o.period_s;
        report["impl"] = session.accelerator().impl_summary();
        std::cout << nlohmann::ordered_json{{"report", report}}.dump() << std::endl;
        // The waveforms are complete when the session (its models) is gone: at return.
        if (!swap.waves_written().empty()) std::cerr << "mrca accel: " << swap.waves_written() << "\n";
        if (!o.out_dir.empty()) {
            std::filesystem::create_directories(o.out_dir);
            const std::filesystem::path dir(o.out_dir);
            write_json(dir / "report.json", report);
            write_json(dir / "config.json", {{"accelerator", config::to_json(params)}, {"architecture", system::to_json(arch)}});
            trace.write((dir / "trace.json").string());
            std::cerr << "mrca accel: wrote " << (dir / "report.json").string() << ", config.json, trace.json ("
                      << trace.size() << " transactions)\n";
        }
        return failed == 0 ? kExitOk : kExitInternal;
    } catch (const UsageError& e) {
        std::cerr << "mrca accel: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const config::ConfigError& e) {
        std::cerr << "mrca accel: " << e.what() << "\n";
        return kExitBadInput;
    }
}

}  // namespace

Command add_accel_command(CLI::App& app) {
    auto o = std::make_shared<AccelOptions>();
    CLI::App* sub = app.add_subcommand("accel", "Replay recorded control steps through the timed accelerator");
    sub->add_option("--states", o->states_file, "JSON Lines of step inputs (the format of 'mrca eval step')")
        ->required()
        ->type_name("FILE");
    o->arch_opt = sub->add_option("--arch", o->arch_file, "Architecture file (JSON, docs/timing.md)")->type_name("FILE");
    sub->add_option("--rtl", o->rtl, "Blocks to run as their RTL twins (" + rtl_names_text() + "; as mrca run --rtl)")->type_name("LIST");
    sub->add_option("--trace-rtl", o->trace_rtl, "Waveforms of the --rtl blocks (as mrca run --trace-rtl)")
        ->type_name("FILE.fst");
    o->policy_opt = sub->add_option("--policy", o->policy, "Collision-avoidance policy (sets the defaults)")
                        ->check(CLI::IsMember({"thesis", "rvo"}))
                        ->capture_default_str();
    o->config_opt = sub->add_option("--config", o->config_file, "Parameter file (JSON, docs/config.md)")->type_name("FILE");
    sub->add_option("--period", o->period_s, "Control period: steps are issued this far apart, s")->capture_default_str();
    sub->add_option("--log-level", o->log_level, "SystemC report level on stderr")
        ->check(CLI::IsMember(log_levels()))
        ->capture_default_str();
    sub->add_option("--out", o->out_dir, "Also write report.json, config.json and trace.json here")->type_name("DIR");
    sub->add_flag("--beat-level", o->beat_level, beat_level_help());
    sub->add_flag("--check", o->check,
                  "Only validate the inputs and print the effective configuration (robots, steps, parameters, "
                  "architecture) as one JSON line");
    return {sub, [o] { return run_accel(*o); }};
}

}  // namespace mrca::app
