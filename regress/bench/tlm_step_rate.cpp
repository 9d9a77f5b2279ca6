// Benchmark: simulated control steps per wall-clock second of the timed
// accelerator, for one (robots, architecture, policy). One configuration per
// process (SystemC elaborates once); run_tlm_bench.py sweeps and takes medians.
//   tlm_step_rate --robots N --arch FILE.json [--policy rvo|thesis] [--steps S] [--seed K] [--spacing M]
// (spacing: the random scene's box side is 1 m + M sqrt(N); default 1.2, crowded)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <systemc>

#include "regress/common/random_states.hpp"
#include "tlm/config/json_fields.hpp"
#include "tlm/config/params_json.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/timed_session.hpp"

using namespace mrca;

int sc_main(int argc, char* argv[]) {
    std::size_t robots = 3;
    std::string arch_file, policy_text = "rvo";
    int steps = 100;
    uint64_t seed = 1;
    double spacing = 1.2;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string k = argv[i], v = argv[i + 1];
        if (k == "--robots") robots = std::stoul(v);
        else if (k == "--arch") arch_file = v;
        else if (k == "--policy") policy_text = v;
        else if (k == "--steps") steps = std::stoi(v);
        else if (k == "--seed") seed = std::stoull(v);
        else if (k == "--spacing") spacing = std::stod(v);
        else {
            std::cerr << "tlm_step_rate: unknown option " << k << "\n";
            return 2;
        }
    }
    try {
        const golden::Policy policy = config::policy_from_text(policy_text, "--policy");
        const golden::ControllerParams p = golden::default_params(policy);
        system::ArchitectureConfig a = system::default_architecture(p.cordic);
        if (!arch_file.empty()) {
            std::ifstream in(arch_file);
            if (!in) throw std::runtime_error(arch_file + ": cannot read");
            std::stringstream text;
            text << in.rdbuf();
            a = system::architecture_from_json(config::parse_strict(text.str()), p.cordic);
        }
        system::TimedSession session(robots, p, a);
        std::mt19937_64 rng(seed);
        std::vector<std::vector<golden::RobotState>> inputs;
        for (int k = 0; k < steps; ++k) inputs.push_back(test::random_states(rng, robots, spacing));
        const auto t0 = std::chrono::steady_clock::now();
        uint64_t cycles = 0;
        for (const auto& s : inputs) cycles += session.step(s).latency_cycles;
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        nlohmann::ordered_json j;
        j["robots"] = robots;
        j["architecture"] = a.name;
        j["policy"] = policy_text;
        j["steps"] = steps;
        j["wall_s"] = wall;
        j["steps_per_s"] = steps / wall;
        j["mean_latency_cycles"] = static_cast<double>(cycles) / steps;
        std::cout << j.dump() << std::endl;
    } catch (const std::exception& e) {
        std::cerr << "tlm_step_rate: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
