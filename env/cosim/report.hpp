// The files of a closed-loop run (docs/closed_loop.md): summary.json and
// trajectories.csv. Every field is documented there.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "env/cosim/closed_loop.hpp"

namespace mrca::cosim {

// What the result does not know about its run.
struct RunInfo {
    std::string scenario;          // name
    std::string policy;            // "rvo" | "thesis" | "orca" | "direct"
    std::string world = "ode";     // "ode" | "kinematic"
    std::string architecture;      // its name
    std::string wheel_controller;  // "smooth" | "turn_then_drive"
    std::optional<uint64_t> seed;
    double duration_s = 0, control_period_s = 0;
    std::size_t trace_steps = 0;   // the trace's cap (0: no trace)
    uint64_t trace_events = 0;
    std::string trace_file;        // "" when none was written
    double wall_s = 0;             // wall clock of the simulation
};

// summary.json. Every field but wall_s and real_time_factor is a pure
// function of the run (same scenario and parameters -> same bytes).
nlohmann::ordered_json summary_json(const LoopResult& r, const RunInfo& info);

// trajectories.csv: a header line, then one line per robot per control-period
// boundary. Numbers are printed in the shortest form that reads back to the
// same double, so two runs agree byte for byte when their doubles do.
void write_trajectories_csv(const LoopResult& r, std::ostream& out);

// The shortest text that reads back to the same double.
std::string shortest(double v);

}  // namespace mrca::cosim
