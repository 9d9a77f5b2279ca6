// Benchmark: simulated control steps per wall-clock second of the timed
// accelerator, for one (robots, architecture, policy), beside the golden
// model's whole step (golden::accelerator_step) on the very same states in
// the same process, so that the ratio timed/golden does not depend on the
// machine's mood between two runs. One configuration per process (SystemC
// elaborates once); run_tlm_bench.py sweeps and takes medians.
//   tlm_step_rate --robots N --arch FILE.json [--policy rvo|thesis] [--steps S] [--seed K] [--spacing M]
//                 [--golden-min-s T] [--beat-level 0|1]
// (spacing: the random scene's box side is 1 m + M sqrt(N); default 1.2, crowded;
// golden-min-s: the golden steps are repeated until they took T seconds, default 0.5;
// beat-level 1: every beat through the 4-phase protocol, private pools too, as mrca run --beat-level)
// Exit 1 if a timed command differs from the golden one: a speed-up must not
// change a value.
#include <chrono>
#include <ctime>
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
    double golden_min_s = 0.5;
    bool beat_level = false;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string k = argv[i], v = argv[i + 1];
        if (k == "--robots") robots = std::stoul(v);
        else if (k == "--arch") arch_file = v;
        else if (k == "--policy") policy_text = v;
        else if (k == "--steps") steps = std::stoi(v);
        else if (k == "--seed") seed = std::stoull(v);
        else if (k == "--spacing") spacing = std::stod(v);
        else if (k == "--golden-min-s") golden_min_s = std::stod(v);
        else if (k == "--beat-level") beat_level = v == "1";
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
        system::UnitFactories units;
        units.beat_level = beat_level;
        system::TimedSession session(robots, p, a, nullptr, "accelerator", units);
        std::mt19937_64 rng(seed);
        std::vector<std::vector<golden::RobotState>> inputs;
        for (int k = 0; k < steps; ++k) inputs.push_back(test::random_states(rng, robots, spacing));
        using Clock = std::chrono::steady_clock;
        const auto seconds_since = [](Clock::time_point t) {
            return std::chrono::duration<double>(Clock::now() - t).count();
        };
        // CPU time of this process as well: a machine shared with other jobs
        // disturbs it less than wall time.
        const auto cpu_now = [] {
            timespec t{};
            clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
            return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
        };

        // Golden first: whole passes over the inputs until golden_min_s has
        // passed (one pass of 64 robots takes milliseconds).
        std::vector<golden::StepResult> expected;
        for (const auto& s : inputs) expected.push_back(golden::accelerator_step(s, p));
        uint64_t golden_steps = 0;
        const auto g0 = Clock::now();
        const double gc0 = cpu_now();
        double golden_wall = 0;
        do {
            for (const auto& s : inputs) {
                const golden::StepResult r = golden::accelerator_step(s, p);
                if (r.commands.size() != s.size()) throw std::runtime_error("golden step lost its commands");
            }
            golden_steps += inputs.size();
            golden_wall = seconds_since(g0);
        } while (golden_wall < golden_min_s);
        const double golden_cpu = cpu_now() - gc0;

        const auto t0 = Clock::now();
        const double c0 = cpu_now();
        uint64_t cycles = 0;
        std::vector<system::StepOutcome> outcomes;
        outcomes.reserve(inputs.size());
        for (const auto& s : inputs) {
            outcomes.push_back(session.step(s));
            cycles += outcomes.back().latency_cycles;
        }
        const double wall = seconds_since(t0);
        const double cpu = cpu_now() - c0;

        std::size_t differing = 0;
        for (std::size_t k = 0; k < inputs.size(); ++k) {
            const auto& got = outcomes[k].result;
            const auto& want = expected[k];
            bool same = outcomes[k].ok && got.commands.size() == want.commands.size() &&
                        got.counters.um_ops == want.counters.um_ops && got.counters.cd_ops == want.counters.cd_ops &&
                        got.counters.vs_ops == want.counters.vs_ops &&
                        got.counters.cordic_ops == want.counters.cordic_ops &&
                        got.counters.iterations == want.counters.iterations &&
                        got.counters.fallbacks == want.counters.fallbacks &&
                        got.counters.overflows == want.counters.overflows &&
                        got.counters.reached == want.counters.reached && got.counters.avoided == want.counters.avoided;
            for (std::size_t i = 0; same && i < want.commands.size(); ++i) {
                const golden::RobotCommand &c = got.commands[i], &w = want.commands[i];
                same = c.vx == w.vx && c.vy == w.vy && c.reached == w.reached && c.avoided == w.avoided &&
                       c.fallback == w.fallback && c.biased == w.biased && c.overflow == w.overflow &&
                       c.iterations == w.iterations && c.free_steps == w.free_steps;
            }
            differing += !same;
        }
        nlohmann::ordered_json j;
        j["robots"] = robots;
        j["architecture"] = a.name;
        j["policy"] = policy_text;
        j["beat_level"] = beat_level;
        j["direct_channels"] = session.accelerator().direct_channels();
        j["steps"] = steps;
        j["wall_s"] = wall;
        j["steps_per_s"] = steps / wall;
        j["mean_latency_cycles"] = static_cast<double>(cycles) / steps;
        j["golden_steps"] = golden_steps;
        j["golden_wall_s"] = golden_wall;
        j["golden_steps_per_s"] = static_cast<double>(golden_steps) / golden_wall;
        // How many golden steps one timed step costs.
        j["ratio"] = (static_cast<double>(golden_steps) / golden_wall) / (steps / wall);
        j["cpu_s"] = cpu;
        j["cpu_steps_per_s"] = steps / cpu;
        j["golden_cpu_s"] = golden_cpu;
        j["golden_cpu_steps_per_s"] = static_cast<double>(golden_steps) / golden_cpu;
        j["cpu_ratio"] = (static_cast<double>(golden_steps) / golden_cpu) / (steps / cpu);
        j["steps_differing_from_golden"] = differing;
        std::cout << j.dump() << std::endl;
        if (differing != 0) {
            std::cerr << "tlm_step_rate: " << differing << " timed steps differ from the golden model\n";
            return 1;
        }
    } catch (const std::exception& e) {
        std::cerr << "tlm_step_rate: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
