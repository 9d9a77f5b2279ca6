// `mrca run [SCENARIO.json]`: the closed loop (docs/closed_loop.md). The ODE robot world steps every 1 ms inside the
// SystemC kernel and drives the timed accelerator through its port; the run
// writes summary.json, config.json, trajectories.csv, trace.json and a plot
// into --out. Exit 0 whenever the run completed, whatever its outcome (the
// summary says what happened); 2 on bad input, with one line naming the field.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <systemc>

#include "app/commands.hpp"
#include "app/options.hpp"
#include "env/cosim/closed_loop.hpp"
#include "env/cosim/report.hpp"
#include "app/rtl_options.hpp"
#include "env/scenario/generators.hpp"
#include "env/scenario/scenario_json.hpp"
#include "env/scenario/validate.hpp"
#include "tlm/config/json_fields.hpp"
#include "tlm/config/params_json.hpp"
#include "tlm/system/architecture.hpp"
#include "tlm/system/trace_recorder.hpp"

extern char** environ;

namespace mrca::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

enum class LogLevel { error, warning, info, debug };

struct RunOptions {
    std::string scenario_file, out_dir = "out/run", policy = "rvo", arch_file, config_file;
    std::string controller, log_level = "info", world = "ode", orca_symmetry = "turn", model = "timed";
    std::string rtl;  // --rtl LIST ("" : all TLM)
    std::string acceleration = "auto";  // --sampled-acceleration auto|finite|zero
    std::string trace_rtl;  // --trace-rtl FILE.fst
    double duration_s = 0;
    uint64_t seed = 0;
    std::size_t trace_steps = 100;
    std::size_t trace_events = 1'000'000;  // the trace stops after the step that reaches it (0: no cap)
    bool no_plot = false;
    bool beat_level = false;  // --beat-level: private pools beat by beat too
    CLI::Option* policy_opt = nullptr;
    CLI::Option* arch_opt = nullptr;
    CLI::Option* config_opt = nullptr;
    CLI::Option* duration_opt = nullptr;
    CLI::Option* seed_opt = nullptr;
    CLI::Option* controller_opt = nullptr;
    CLI::Option* symmetry_opt = nullptr;
    CLI::Option* model_opt = nullptr;
};

LogLevel g_log_level = LogLevel::info;

LogLevel parse_log_level(const std::string& s) {
    if (s == "error") return LogLevel::error;
    if (s == "warning") return LogLevel::warning;
    if (s == "debug") return LogLevel::debug;
    return LogLevel::info;
}

// SystemC's warnings and infos as one stderr line each (stdout carries the
// report); errors keep SystemC's default handling (an exception).
void report_handler(const sc_core::sc_report& rep, const sc_core::sc_actions& actions) {
    const sc_core::sc_severity sev = rep.get_severity();
    if (sev >= sc_core::SC_ERROR) {
        sc_core::sc_report_handler::default_handler(rep, actions & ~sc_core::SC_DISPLAY);
        return;
    }
    const bool show = (sev == sc_core::SC_WARNING && g_log_level >= LogLevel::warning) ||
                      (sev == sc_core::SC_INFO && g_log_level >= LogLevel::debug);
    if (show)
        std::cerr << "mrca run: systemc " << (sev == sc_core::SC_WARNING ? "warning" : "info") << ": "
                  << rep.get_msg_type() << ": " << rep.get_msg() << "\n";
}

// The scenario: the file, or the built-in default scene; then the command
// line's overrides, validated again.
scenario::Scenario load_scenario(const RunOptions& o) {
    scenario::Scenario s =
        o.scenario_file.empty() ? scenario::make_scenario("default") : scenario::load(o.scenario_file);
    if (o.duration_opt->count() > 0) s.duration_s = o.duration_s;
    if (o.seed_opt->count() > 0) s.seed = o.seed;
    if (o.controller_opt->count() > 0) s.wheel_controller = control::parse_wheel_controller(o.controller);
    try {
        scenario::validate(s);
    } catch (const scenario::ScenarioError& e) {
        if (e.field() == "duration_s" && o.duration_opt->count() > 0) throw UsageError("--duration: " + e.problem());
        throw;
    }
    return s;
}

// The accelerator's parameters: the defaults of the policy, then the
// scenario's "accelerator" object, then the --config file (its keys win),
// then an explicit --policy (replaces the policy, keeps the other keys).
golden::ControllerParams load_params(const RunOptions& o, const scenario::Scenario& s, ordered_json* effective) {
    nlohmann::json j = nlohmann::json::object();
    if (s.accelerator.is_object()) {
        config::params_from_json(s.accelerator, golden::Policy::rvo, "accelerator");  // checks it alone
        j = s.accelerator;
    }
    if (o.config_opt->count() > 0) {
        nlohmann::json c;
        try {
            c = config::parse_strict(read_text_file("--config", o.config_file));
            config::params_from_json(c, golden::Policy::rvo);
        } catch (const config::ConfigError& e) {
            throw UsageError("--config " + o.config_file + ": " + e.what());
        }
        j.merge_patch(c);
    }
    // A software policy keeps the parameters' policy: it only reads v_max,
    // the planner's gain and the target tolerance from them.
    if (o.policy_opt->count() > 0 && !cosim::is_software_policy(o.policy)) j["policy"] = o.policy;
    const golden::ControllerParams p = config::params_from_json(j, golden::Policy::rvo, "accelerator");
    *effective = config::to_json(p);
    return p;
}

void write_text(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw UsageError(path.string() + ": cannot write");
}

fs::path executable_dir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : exe.parent_path();
}

fs::path plot_script() {
    const fs::path beside = executable_dir() / "plot_trajectories.py";
    std::error_code ec;
    if (!beside.empty() && fs::exists(beside, ec)) return beside;
#ifdef MRCA_PLOT_SCRIPT
    if (fs::exists(MRCA_PLOT_SCRIPT, ec)) return MRCA_PLOT_SCRIPT;
#endif
    return {};
}

// Runs `python script dir`, stdout to /dev/null; returns its exit status, or -1.
int spawn_python(const std::string& python, const fs::path& script, const fs::path& dir) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    std::vector<std::string> args = {python, script.string(), dir.string()};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, python.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) return -1;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) return -1;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The plot (app/plot_trajectories.py). Python interpreters tried in order:
// $MRCA_PYTHON, python3 on the PATH, Debian's /usr/bin/python3; the script
// exits 3 when matplotlib is missing. Returns the plot's path or "" with a
// one-line note.
std::string make_plot(const fs::path& dir, std::string* note) {
    const fs::path script = plot_script();
    if (script.empty()) {
        *note = "no plot: plot_trajectories.py not found beside the mrca binary";
        return "";
    }
    std::vector<std::string> pythons;
    if (const char* env = std::getenv("MRCA_PYTHON"); env != nullptr && *env != '\0') pythons.push_back(env);
    pythons.push_back("python3");
    pythons.push_back("/usr/bin/python3");
    bool any_python = false;
    for (const std::string& py : pythons) {
        const int rc = spawn_python(py, script, dir);
        if (rc == 0) return (dir / "trajectories.png").string();
        if (rc == 3) {
            any_python = true;
            continue;
        }
        if (rc == -1 || rc == 127) continue;
        *note = "no plot: " + script.string() + " failed (exit " + std::to_string(rc) + ")";
        return "";
    }
    *note = any_python ? "no plot: python3 has no matplotlib (Debian: apt-get install python3-matplotlib)"
                       : "no plot: python3 not found (Debian: apt-get install python3 python3-matplotlib)";
    return "";
}

std::string fixed(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

// The human summary on stdout.
void print_table(const ordered_json& s, const std::vector<std::string>& files) {
    std::ostream& o = std::cout;
    const auto& acc = s["accelerator"];
    const auto& safety = s["safety"];
    const bool golden = s.contains("accelerator_model");
    const bool software = s["architecture"].is_null() && !golden;
    const std::string world = s.contains("world") ? s["world"].get<std::string>() : "ode";
    o << "mrca run: " << s["scenario"].get<std::string>() << " (" << s["robot_count"].get<std::size_t>()
      << " robots, policy " << s["policy"].get<std::string>() << ", "
      << (software ? std::string("software, no accelerator")
                   : golden ? std::string("golden model, untimed")
                            : s["architecture"].get<std::string>())
      << ", "
      << (world == "ode" ? s["wheel_controller"].get<std::string>() + " wheels" : world + " world") << ")\n";
    std::string rtl;
    bool all = !software && !golden;
    if (!software && !golden) {
        for (auto it = s["impl"].begin(); it != s["impl"].end(); ++it) {
            if (it.value() == "rtl") rtl += (rtl.empty() ? "" : ", ") + it.key();
            else all = false;
        }
    }
    if (all) o << "  as Verilated RTL    all blocks\n";
    else if (!rtl.empty()) o << "  as Verilated RTL    " << rtl << " (the rest TLM)\n";
    double last_arrival = 0;
    for (const auto& r : s["robots"])
        if (!r["arrival_s"].is_null()) last_arrival = std::max(last_arrival, r["arrival_s"].get<double>());
    o << "  robots reached      " << s["reached_count"].get<std::size_t>() << "/" << s["robot_count"].get<std::size_t>();
    if (s["all_reached"].get<bool>()) o << " (last arrival " << fixed(last_arrival, 3) << " s)";
    o << "; run ended at " << fixed(s["end_s"].get<double>(), 3) << " s of " << fixed(s["duration_s"].get<double>(), 1)
      << " s" << (s["stopped_early"].get<bool>() ? " (everyone home)" : "") << "\n";
    o << "  physical contacts   " << safety["physical_contacts"].get<std::size_t>() << "\n";
    if (!safety["min_separation_m"].is_null()) {
        o << "  min separation      " << fixed(safety["min_separation_m"].get<double>(), 4) << " m (robots "
          << safety["min_separation_pair"][0].get<int>() << " and " << safety["min_separation_pair"][1].get<int>()
          << " at " << fixed(safety["min_separation_s"].get<double>(), 3) << " s; footprint "
          << fixed(safety["footprint_m"].get<double>(), 4) << " m)\n";
    }
    if (software) {
        o << "  policy steps        " << acc["steps"].get<uint64_t>() << " (software, answered at the sample instant; "
          << acc["avoided"].get<uint64_t>() << " avoiding commands); wheel clips " << s["wheel_clips"].get<uint64_t>()
          << "\n";
    } else if (golden) {
        o << "  golden steps        " << acc["steps"].get<uint64_t>() << " (answered at the sample instant; "
          << acc["avoided"].get<uint64_t>() << " avoiding commands)\n";
        o << "  overflows/fallbacks " << acc["overflows"].get<uint64_t>() << " / " << acc["fallbacks"].get<uint64_t>()
          << "; wheel clips " << s["wheel_clips"].get<uint64_t>() << "; quantisation saturations "
          << s["quantisation_saturations"].get<uint64_t>() << "\n";
    } else {
        const auto& l = acc["latency_cycles"];
        o << "  latency (cycles)    p50 " << l["p50"].get<uint64_t>() << ", p99 " << l["p99"].get<uint64_t>()
          << ", max " << l["max"].get<uint64_t>() << " (p99 " << fixed(acc["latency_us"]["p99"].get<double>(), 2)
          << " us at " << acc["clock_ns"].get<double>() << " ns), " << acc["steps"].get<uint64_t>() << " steps\n";
        o << "  deadline misses     " << acc["deadline_misses"].get<uint64_t>() << " (skipped periods "
          << acc["skipped_periods"].get<uint64_t>() << ", failed steps " << acc["failed_steps"].get<uint64_t>()
          << ")\n";
        o << "  overflows/fallbacks " << acc["overflows"].get<uint64_t>() << " / " << acc["fallbacks"].get<uint64_t>()
          << "; wheel clips " << s["wheel_clips"].get<uint64_t>() << "; quantisation saturations "
          << s["quantisation_saturations"].get<uint64_t>() << "\n";
    }
    o << "  real-time factor    " << fixed(s["real_time_factor"].is_null() ? 0.0 : s["real_time_factor"].get<double>(), 2)
      << " (" << fixed(s["end_s"].get<double>(), 1) << " s robot time in " << fixed(s["wall_s"].get<double>(), 2)
      << " s wall)\n";
    if (s["robots"].size() <= 16) {
        for (const auto& r : s["robots"]) {
            o << "  robot " << r["id"].get<int>() << ": ";
            if (r["reached"].get<bool>())
                o << "reached at " << fixed(r["arrival_s"].get<double>(), 3) << " s";
            else
                o << "NOT reached (" << fixed(r["final_distance_m"].get<double>(), 3) << " m from its target)";
            o << ", path " << fixed(r["path_length_m"].get<double>(), 3) << " m";
            if (!r["path_ratio"].is_null()) o << " (x" << fixed(r["path_ratio"].get<double>(), 3) << ")";
            if (!r["min_separation_m"].is_null())
                o << ", nearest " << fixed(r["min_separation_m"].get<double>(), 3) << " m";
            o << "\n";
        }
    }
    for (std::size_t k = 0; k < files.size(); ++k) o << (k == 0 ? "wrote " : "      ") << files[k] << "\n";
    o << std::flush;
}

void write_outputs(const RunOptions& o, const fs::path& dir, const scenario::Scenario& s,
                   const golden::ControllerParams& params, const system::ArchitectureConfig& arch,
                   const ordered_json& params_json, const cosim::LoopResult& r, const system::TraceRecorder& trace,
                   double wall_s, const RtlSwap& swap);

// --sampled-acceleration auto: 0 under rvo, whose commands are velocities
// held for a period, so the last period's change does not go on (its update
// unit would extrapolate it: docs/closed_loop.md "Sampling"); the velocity
// change under thesis, whose update unit predicts 1 s ahead with it.
bool zero_acceleration(const RunOptions& o, const golden::ControllerParams& params) {
    if (o.acceleration == "auto") return !cosim::is_software_policy(o.policy) && params.policy == golden::Policy::rvo;
    return o.acceleration == "zero";
}

cosim::LoopConfig cfg_of(const RunOptions& o, const scenario::Scenario& s, const golden::ControllerParams& params) {
    cosim::LoopConfig c;
    c.scenario = s;
    c.params = params;
    c.orca_symmetry = cosim::parse_orca_symmetry(o.orca_symmetry);
    c.golden_accelerator = o.model == "golden" && !cosim::is_software_policy(o.policy);
    c.zero_acceleration = zero_acceleration(o, params);
    return c;
}

int run(const RunOptions& o) {
    g_log_level = parse_log_level(o.log_level);
    fs::path dir;
    scenario::Scenario s;
    golden::ControllerParams params;
    system::ArchitectureConfig arch;
    RtlSwap swap;
    ordered_json params_json;
    try {
        s = load_scenario(o);
        params = load_params(o, s, &params_json);
        arch = load_architecture(o.arch_opt->count() > 0 ? &o.arch_file : nullptr, params.cordic);
        swap = load_rtl_swap(o.rtl, o.trace_rtl, arch, params);
        swap.check_robots(s.robots.size());
        if (cosim::is_software_policy(o.policy)) {
            if (o.policy == "orca" && !cosim::orca_available())
                throw UsageError("--policy orca: " + cosim::orca_unavailable_fix());
            if (!o.rtl.empty()) throw UsageError("--rtl: there is no accelerator under --policy " + o.policy);
        }
        if (o.model == "golden") {
            if (cosim::is_software_policy(o.policy))
                throw UsageError("--accelerator-model: there is no accelerator under --policy " + o.policy);
            if (!o.rtl.empty()) throw UsageError("--rtl: the golden accelerator model has no RTL twins");
            if (o.arch_opt->count() > 0) throw UsageError("--arch: the golden accelerator model has no architecture");
        }
        if (o.symmetry_opt->count() > 0 && o.policy != "orca")
            throw UsageError("--orca-symmetry: applies to --policy orca only");
        dir = o.out_dir;
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec || !fs::is_directory(dir)) throw UsageError("--out " + o.out_dir + ": cannot create: " + ec.message());
    } catch (const scenario::ScenarioError& e) {
        std::cerr << "mrca run: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const config::ConfigError& e) {
        std::cerr << "mrca run: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const UsageError& e) {
        std::cerr << "mrca run: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::invalid_argument& e) {  // parse_wheel_controller
        std::cerr << "mrca run: --controller: " << e.what() << "\n";
        return kExitBadInput;
    }

    sc_core::sc_report_handler::set_handler(report_handler);
    system::TraceRecorder trace;
    cosim::LoopConfig cfg = cfg_of(o, s, params);
    cfg.arch = arch;
    cfg.trace_steps = o.trace_steps;
    cfg.trace_max_events = o.trace_events;
    cfg.units = swap.factories();
    cfg.units.beat_level = o.beat_level;
    cfg.world = world::parse_world_kind(o.world);
    if (cosim::is_software_policy(o.policy)) cfg.software_policy = o.policy;
    const auto wall0 = std::chrono::steady_clock::now();
    auto last_print = wall0;
    bool printed = false;
    cfg.progress = [&](const cosim::LoopProgress& p) {
        if (g_log_level < LogLevel::info) return;
        const auto now = std::chrono::steady_clock::now();
        const double wall = std::chrono::duration<double>(now - wall0).count();
        if (wall < 3.0 || std::chrono::duration<double>(now - last_print).count() < 2.0) return;
        last_print = now;
        printed = true;
        std::cerr << "mrca run: robot time " << fixed(p.t_s, 1) << " / " << fixed(p.duration_s, 1) << " s, "
                  << p.arrived << "/" << p.robots << " arrived, RTF " << fixed(p.t_s / wall, 2) << "\n";
    };

    const cosim::LoopResult r = cosim::run_closed_loop(cfg, &trace);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (printed)
        std::cerr << "mrca run: done: robot time " << fixed(r.end_s, 1) << " s in " << fixed(wall_s, 1) << " s wall\n";

    try {
        write_outputs(o, dir, s, params, arch, params_json, r, trace, wall_s, swap);
    } catch (const std::runtime_error& e) {  // UsageError, TraceRecorder::write
        std::cerr << "mrca run: " << e.what() << "\n";
        return kExitInternal;
    }
    return kExitOk;
}

void write_outputs(const RunOptions& o, const fs::path& dir, const scenario::Scenario& s,
                   const golden::ControllerParams& params, const system::ArchitectureConfig& arch,
                   const ordered_json& params_json, const cosim::LoopResult& r, const system::TraceRecorder& trace,
                   double wall_s, const RtlSwap& swap) {
    std::vector<std::string> files;
    {
        std::ostringstream csv;
        cosim::write_trajectories_csv(r, csv);
        write_text(dir / "trajectories.csv", csv.str());
    }
    cosim::RunInfo info;
    info.scenario = s.name;
    info.policy = r.software_policy ? o.policy : params.policy == golden::Policy::thesis ? "thesis" : "rvo";
    info.world = o.world;
    info.architecture = arch.name;
    info.wheel_controller = control::to_string(s.wheel_controller);
    info.seed = s.seed;
    info.duration_s = s.duration_s;
    info.control_period_s = s.control_period_s;
    const bool untimed = r.software_policy || r.golden_accelerator;
    info.trace_steps = untimed ? 0 : o.trace_steps;
    info.wall_s = wall_s;
    // A software policy and the golden model make no transactions: no trace.
    const bool traced = o.trace_steps > 0 && !untimed;
    if (traced) {
        trace.write((dir / "trace.json").string());
        info.trace_file = "trace.json";
        info.trace_events = trace.size();
    }
    ordered_json config;
    config["accelerator"] = params_json;
    config["architecture"] = r.golden_accelerator ? ordered_json(nullptr) : system::to_json(arch);
    config["scenario"] = ordered_json::parse(scenario::to_text(s));
    config["run"] = {{"wheel_controller", info.wheel_controller},
                     {"arrival_tolerance_m", r.tolerance_m},
                     {"arrival_stopped_tolerance_m", r.stopped_tolerance_m},
                     {"trace_steps", o.trace_steps},
                     {"physics_step_s", scenario::kPhysicsStep_s}};
    // Only when not the default, so that earlier runs keep their bytes.
    if (o.trace_events != RunOptions{}.trace_events) config["run"]["trace_events"] = o.trace_events;
    if (o.beat_level) config["run"]["beat_level"] = true;
    // Only when they differ from the defaults, so ODE runs under the
    // accelerator keep their bytes.
    if (o.world != "ode") config["run"]["world"] = o.world;
    // The acceleration sent (ODE; discs always send 0).
    if (o.world == "ode") config["run"]["sampled_acceleration"] = zero_acceleration(o, params) ? "zero" : "finite";
    if (r.golden_accelerator) config["run"]["accelerator_model"] = "golden";
    if (r.software_policy) {
        const cosim::SoftwarePolicyParams sp = cosim::software_params(cfg_of(o, s, params));
        config["run"]["software_policy"] = {{"name", o.policy},
                                            {"time_step_s", sp.period_s},
                                            {"radius_m", sp.radius_m},
                                            {"max_speed_m_s", sp.v_max_m_s},
                                            {"gain_per_s", sp.gain_per_s},
                                            {"tolerance_m", sp.tolerance_m},
                                            {"neighbor_dist_m", sp.neighbor_dist_m},
                                            {"max_neighbors", sp.max_neighbors},
                                            {"time_horizon_s", sp.time_horizon_s},
                                            {"time_horizon_obst_s", sp.time_horizon_obst_s}};
        if (o.policy == "orca") {
            ordered_json& j = config["run"]["software_policy"];
            j["symmetry"] = cosim::to_string(sp.symmetry);
            if (sp.symmetry == cosim::OrcaSymmetry::turn) j["turn_rad"] = sp.turn_rad;
            if (sp.symmetry == cosim::OrcaSymmetry::noise) {
                j["noise_m_s"] = sp.noise_m_s;
                j["noise_seed"] = sp.noise_seed;
            }
        }
    }
    write_text(dir / "config.json", config.dump(2) + "\n");
    const ordered_json summary = cosim::summary_json(r, info);
    write_text(dir / "summary.json", summary.dump(2) + "\n");
    files.push_back((dir / "summary.json").string());
    std::string note;
    if (!o.no_plot) {
        const std::string png = make_plot(dir, &note);
        if (!png.empty()) files.push_back(png);
    }
    files.push_back((dir / "trajectories.csv").string());
    if (traced) {
        const bool capped = r.trace_steps_recorded < std::min<std::size_t>(r.steps_answered, o.trace_steps);
        std::string t = (dir / "trace.json").string() + " (" + std::to_string(r.trace_steps_recorded) + " of " +
                        std::to_string(r.steps_answered) + " steps; " +
                        (capped ? std::to_string(trace.size()) + " transactions, --trace-events)" : "--trace-steps)");
        files.push_back(t);
    }
    files.push_back((dir / "config.json").string());
    if (!swap.waves_written().empty()) files.push_back(swap.waves_written());
    print_table(summary, files);
    if (!note.empty() && g_log_level >= LogLevel::warning) std::cerr << "mrca run: " << note << "\n";
}

// --rtl's help, from the swap's own list of names (a typed copy fell behind
// once: it left out controller and scheduler).
std::string rtl_help() {
    return "Blocks to run as their Verilated RTL twins: comma-separated of " + rtl_names_text() +
           ", or all\n(this build has " + rtl_names_text(" and ") + "; summary.json's impl says what ran)";
}

}  // namespace

Command add_run_command(CLI::App& app) {
    auto o = std::make_shared<RunOptions>();
    CLI::App* sub = app.add_subcommand("run", "Run the closed loop: ODE robots driven by the timed accelerator");
    sub->add_option("SCENARIO", o->scenario_file, "Scenario file (JSON, docs/scenario.md); default: the built-in scene")
        ->type_name("FILE");
    sub->add_option("--out", o->out_dir, "Directory for summary.json, trajectories.csv, trace.json, the plot")
        ->type_name("DIR")
        ->capture_default_str();
    o->policy_opt = sub->add_option("--policy", o->policy, "Collision-avoidance policy: thesis, rvo (the accelerator) or the software references orca, direct\n(no accelerator; docs/closed_loop.md); overrides the scenario's")
                        ->check(CLI::IsMember({"thesis", "rvo", "orca", "direct"}));
    sub->add_option("--world", o->world,
                    "Robot world: ode (physics, wheel controllers) or kinematic (holonomic discs, fast)")
        ->check(CLI::IsMember(world::world_kind_names()))
        ->capture_default_str();
    o->config_opt = sub->add_option("--config", o->config_file,
                                    "Accelerator parameters (JSON, docs/config.md); its keys win over the scenario's")
                        ->type_name("FILE");
    o->arch_opt = sub->add_option("--arch", o->arch_file, "Architecture file (JSON); default: thesis-parallel")
                      ->type_name("FILE");
    o->duration_opt = sub->add_option("--duration", o->duration_s, "Robot time limit, s (overrides the scenario's)")
                          ->type_name("S");
    o->seed_opt = sub->add_option("--seed", o->seed,
                                  "Seed recorded with the run; only --orca-symmetry noise draws random numbers from it")
                      ->type_name("N");
    o->model_opt =
        sub->add_option("--accelerator-model", o->model,
                        "timed (the SystemC accelerator: cycles, architecture, --rtl) or golden (the golden model at the "
                        "sample instant:\nthe same commands, no timing; the same motion while timed answers take under "
                        "1 ms; fast at hundreds of robots)")
            ->check(CLI::IsMember({"timed", "golden"}))
            ->capture_default_str();
    o->symmetry_opt =
        sub->add_option("--orca-symmetry", o->orca_symmetry,
                        "How --policy orca breaks exactly symmetric encounters: turn (every preferred velocity 0.05 rad "
                        "clockwise),\nnoise (RVO2's examples' random perturbation, seeded by --seed) or none (pure ORCA)")
            ->check(CLI::IsMember(cosim::orca_symmetry_names()))
            ->capture_default_str();
    sub->add_option("--sampled-acceleration", o->acceleration,
                    "The acceleration the accelerator sees in ODE: finite (the velocity change over the last period), "
                    "zero,\nor auto (zero under rvo, finite under thesis; docs/closed_loop.md \"Sampling\")")
        ->check(CLI::IsMember({"auto", "finite", "zero"}))
        ->capture_default_str();
    o->controller_opt = sub->add_option("--controller", o->controller, "Wheel controller (overrides the scenario's)")
                            ->check(CLI::IsMember(control::wheel_controller_names()));
    sub->add_option("--trace-steps", o->trace_steps, "Transaction trace of the first N control steps (0: no trace)")
        ->type_name("N")
        ->check(CLI::Range(0, 1000000000))
        ->capture_default_str();
    sub->add_option("--trace-events", o->trace_events,
                    "The trace stops after the step in which it holds N transactions (about 100 bytes each in "
                    "trace.json; 0: no cap)")
        ->type_name("N")
        ->check(CLI::Range(0, 1000000000))
        ->capture_default_str();
    sub->add_option("--rtl", o->rtl, rtl_help())->type_name("LIST");
    sub->add_option("--trace-rtl", o->trace_rtl,
                    "Waveforms of the --rtl blocks: one FST per Verilated unit, FILE's stem + '.' + instance + '.fst'")
        ->type_name("FILE.fst");
    sub->add_flag("--no-plot", o->no_plot, "Do not draw trajectories.png");
    sub->add_flag("--beat-level", o->beat_level, beat_level_help());
    sub->add_option("--log-level", o->log_level, "stderr: error, warning, info (progress lines), debug")
        ->check(CLI::IsMember({"error", "warning", "info", "debug"}))
        ->capture_default_str();
    sub->footer(
        "Exit 0 when the run completed, whatever the robots did (summary.json says); 2 on bad input, with one\n"
        "line 'mrca run: FIELD: problem'. Reference: docs/closed_loop.md.\n");
    return {sub, [o] { return run(*o); }};
}

}  // namespace mrca::app
