// mrca: command-line front end of the virtual prototype (docs/design.md,
// Command line).
// Each subcommand lives in its own file (see commands.hpp); this file only
// parses the command line and reports usage errors on one line.
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "app/commands.hpp"

#ifndef MRCA_VERSION
#define MRCA_VERSION "unknown"
#endif

namespace {

// Before main(): SystemC prints a banner on stdout unless this is set, and
// stdout carries the JSON Lines of `mrca eval`.
const int kQuietBanner = setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 0);

// CLI11 reports "mrca bogus" as a missing subcommand; name the word instead.
std::string describe_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
        std::string names;
        for (const CLI::App* s : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + s->get_name();
        return std::string("unknown command '") + argv[1] + "' (commands: " + names + ")";
    }
    return std::string(e.what()) + " (run with --help for usage)";
}

// "mrca eval: " when the error belongs to a subcommand, else "mrca: ".
std::string error_prefix(const CLI::App& app) {
    auto selected = app.get_subcommands();
    return selected.empty() ? "mrca: " : "mrca " + selected.front()->get_name() + ": ";
}

}  // namespace

// SystemC owns main() (the timed model links its kernel) and calls sc_main.
extern "C" int sc_main(int argc, char** argv) {
    using namespace mrca::app;
    (void)kQuietBanner;
    CLI::App app{"mrca: virtual prototype of a multi-robot collision-avoidance accelerator\n"
                 "(SystemC/TLM-2.0 model, bit-exact integer golden model, RTL).",
                 "mrca"};
    app.set_version_flag("--version", std::string("mrca ") + MRCA_VERSION, "Print the version and exit");
    app.require_subcommand(1);
    app.footer("Run 'mrca COMMAND --help' for the options of a command. Reference: docs/.");

    std::vector<Command> commands;
    commands.push_back(add_eval_command(app));
    commands.push_back(add_accel_command(app));
    commands.push_back(add_synth_command(app));
    commands.push_back(add_run_command(app));
    commands.push_back(add_scenario_command(app));
    commands.push_back(add_explore_command(app));
    commands.push_back(add_spec_command(app));

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version exit 0 through CLI11; every real error is one line.
        if (e.get_exit_code() == 0) return app.exit(e);
        std::cerr << error_prefix(app) << describe_error(app, e, argc, argv) << "\n";
        return kExitBadInput;
    }

    try {
        for (const Command& c : commands) {
            if (c.sub->parsed()) return c.run();
        }
    } catch (const std::exception& e) {
        std::cerr << error_prefix(app) << "internal error: " << e.what() << "\n";
        return kExitInternal;
    }
    return kExitInternal;  // unreachable: require_subcommand(1)
}
