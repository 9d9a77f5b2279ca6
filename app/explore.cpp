// `mrca explore SPACE.json --out DIR ...`: architecture exploration. The
// sweep engine is Python (explore/mrca_explore: Optuna carries the study,
// matplotlib draws the plots); this command only starts it with the venv's
// interpreter and tells it which mrca binary to measure each point with.
// Every option is the engine's (`mrca explore --help`).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.hpp"

#ifndef MRCA_EXPLORE_DIR
#define MRCA_EXPLORE_DIR "explore"
#endif
#ifndef MRCA_VENV_PYTHON
#define MRCA_VENV_PYTHON ""
#endif

namespace mrca::app {

namespace {

namespace fs = std::filesystem;

struct ExploreOptions {
    std::vector<std::string> args;
};

// $MRCA_PYTHON, else the venv the set-up made (it holds Optuna), else none.
std::string python_for_explore() {
    if (const char* env = std::getenv("MRCA_PYTHON"); env != nullptr && *env != '\0') return env;
    std::error_code ec;
    if (*MRCA_VENV_PYTHON != '\0' && fs::exists(MRCA_VENV_PYTHON, ec)) return MRCA_VENV_PYTHON;
    return "";
}

int run_explore(const ExploreOptions& o) {
    const std::string python = python_for_explore();
    if (python.empty()) {
        std::cerr << "mrca explore: no Python environment with Optuna (run 'make configure' to create "
                  << MRCA_VENV_PYTHON << ", or set MRCA_PYTHON)\n";
        return kExitBadInput;
    }
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) ::setenv("MRCA_BIN", self.c_str(), 0);
    const char* old = std::getenv("PYTHONPATH");
    const std::string path = std::string(MRCA_EXPLORE_DIR) + (old != nullptr && *old != '\0' ? ":" + std::string(old) : "");
    ::setenv("PYTHONPATH", path.c_str(), 1);
    std::vector<std::string> argv_s = {python, "-m", "mrca_explore"};
    argv_s.insert(argv_s.end(), o.args.begin(), o.args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(python.c_str(), argv.data());
    std::cerr << "mrca explore: cannot start " << python << "\n";
    return kExitInternal;
}

}  // namespace

Command add_explore_command(CLI::App& app) {
    auto o = std::make_shared<ExploreOptions>();
    CLI::App* sub = app.add_subcommand(
        "explore", "Sweep architectures and parameters; every point measured; the Pareto front (docs/explore.md)");
    // Everything after `explore` belongs to the engine, --help included.
    sub->prefix_command();
    sub->set_help_flag();
    return {sub, [o, sub] {
                ExploreOptions opts = *o;
                opts.args = sub->remaining();
                return run_explore(opts);
            }};
}

}  // namespace mrca::app
