// The subcommands of `mrca`. Each lives in its own file and registers itself
// on the top-level CLI11 app; main() runs the one that was parsed.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace mrca::app {

// Exit codes shared by every subcommand (docs/eval.md).
constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;  // a bug: an unexpected exception
constexpr int kExitBadInput = 2;  // bad command line, configuration or input

struct Command {
    CLI::App* sub = nullptr;   // the parsed subcommand
    std::function<int()> run;  // runs it after parsing; returns the exit code
};

// `mrca eval BLOCK ...` (app/eval.cpp).
Command add_eval_command(CLI::App& app);
// `mrca synth [BLOCK|all] ...` (app/synth.cpp): area through Yosys.
Command add_synth_command(CLI::App& app);
// `mrca accel --states FILE ...` (app/accel.cpp).
Command add_accel_command(CLI::App& app);
// `mrca run [SCENARIO.json] ...` (app/run.cpp): the closed loop.
Command add_run_command(CLI::App& app);
// `mrca explore SPACE ...` (app/explore.cpp): architecture sweeps, in Python.
Command add_explore_command(CLI::App& app);
// `mrca scenario KIND ...` (app/scenario_cmd.cpp): writes a scenario file.
Command add_scenario_command(CLI::App& app);
// `mrca spec --out DIR ...` (app/spec.cpp): the hardware handoff package.
Command add_spec_command(CLI::App& app);

}  // namespace mrca::app
