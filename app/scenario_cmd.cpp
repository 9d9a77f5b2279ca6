// `mrca scenario KIND [options]`: writes a built-in scene as a scenario file
// (docs/scenario.md), on stdout or into -o FILE. Bad options get one line
// naming the option, exit 2.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "env/scenario/generators.hpp"
#include "env/scenario/scenario_json.hpp"
#include "tlm/golden/robot_controller.hpp"

namespace mrca::app {

namespace {

struct ScenarioOptions {
    std::string kind, output, controller, name;
    int robots = 0;
    double radius = 0, box = 0, spacing = 0, duration = 0, period = 0;
    uint64_t seed = 0;
    std::map<std::string, CLI::Option*> opts;
};

bool given(const ScenarioOptions& o, const char* name) { return o.opts.at(name)->count() > 0; }

// The generators name their fields; the user typed options.
std::string option_of(const std::string& field) {
    static const std::map<std::string, std::string> names = {
        {"robots", "--robots"},     {"radius_m", "--radius"},   {"seed", "--seed"},
        {"box_m", "--box"},         {"spacing_m", "--spacing"}, {"duration_s", "--duration"},
        {"control_period_s", "--control-period"}, {"name", "--name"}, {"wheel_controller", "--controller"}};
    auto it = names.find(field);
    return it == names.end() ? field : it->second;
}

// The closest two robots' starts (or targets), m, and which robots.
struct Closest {
    double d = INFINITY;
    std::size_t a = 0, b = 0;
};
Closest closest_pair(const scenario::Scenario& s, bool targets) {
    Closest c;
    for (std::size_t i = 0; i < s.robots.size(); ++i)
        for (std::size_t j = i + 1; j < s.robots.size(); ++j) {
            const auto& p = targets ? s.robots[i].target : s.robots[i].start;
            const auto& q = targets ? s.robots[j].target : s.robots[j].start;
            const double d = (p - q).norm();
            if (d < c.d) c = {d, i, j};
        }
    return c;
}

// A scene whose robots start closer than the rvo policy's collision radius
// (r2), or whose targets are closer than its radius against a parked robot
// (r2_reached), is legal but leaves the policy only its slower candidates
// there (r2_levels): say so on stderr, one line each (the circle's ring
// stops growing at the floor, so a circle of more than ~235 robots starts
// that way).
void warn_if_crowded(const scenario::Scenario& s) {
    const golden::ControllerParams p = golden::default_params(golden::Policy::rvo);
    for (bool targets : {false, true}) {
        const double r = std::sqrt((targets ? p.r2_reached : p.r2).to_real());
        const Closest c = closest_pair(s, targets);
        if (c.d >= r) continue;
        char line[320];
        std::snprintf(line, sizeof line,
                      "mrca scenario: warning: robots %d and %d %s %.4f m apart, inside the rvo policy's %s of "
                      "%.4f m (%s): there only its slower candidates can be free (r2_levels); fewer robots or more "
                      "room avoid that",
                      s.robots[c.a].id, s.robots[c.b].id, targets ? "have targets" : "start", c.d,
                      targets ? "radius against a parked robot" : "collision radius", r,
                      targets ? "r2_reached" : "r2");
        std::cerr << line << "\n";
    }
}

int run_scenario(const ScenarioOptions& o) {
    try {
        scenario::GeneratorOptions g;
        if (given(o, "--robots")) g.robots = o.robots;
        if (given(o, "--radius")) g.radius_m = o.radius;
        if (given(o, "--seed")) g.seed = o.seed;
        if (given(o, "--box")) g.box_m = o.box;
        if (given(o, "--spacing")) g.spacing_m = o.spacing;
        if (given(o, "--duration")) g.duration_s = o.duration;
        if (given(o, "--control-period")) g.control_period_s = o.period;
        if (given(o, "--controller")) g.wheel_controller = control::parse_wheel_controller(o.controller);
        if (given(o, "--name")) g.name = o.name;
        const scenario::Scenario s = scenario::make_scenario(o.kind, g);
        warn_if_crowded(s);
        if (o.output.empty() || o.output == "-") {
            std::cout << scenario::to_text(s) << std::flush;
        } else {
            scenario::save(s, o.output);
        }
        return kExitOk;
    } catch (const scenario::ScenarioError& e) {
        if (e.field().empty())
            std::cerr << "mrca scenario: " << e.what() << "\n";
        else
            std::cerr << "mrca scenario: " << option_of(e.field()) << ": " << e.problem() << "\n";
        return kExitBadInput;
    } catch (const std::invalid_argument& e) {
        std::cerr << "mrca scenario: --controller: " << e.what() << "\n";
        return kExitBadInput;
    }
}

}  // namespace

Command add_scenario_command(CLI::App& app) {
    auto o = std::make_shared<ScenarioOptions>();
    CLI::App* sub = app.add_subcommand("scenario", "Write a built-in scene as a scenario file (docs/scenario.md)");
    sub->add_option("KIND", o->kind, "Scene")->required()->check(CLI::IsMember(scenario::scenario_kinds()));
    o->opts["--robots"] = sub->add_option("--robots", o->robots, "Number of robots (circle, random)")->type_name("N");
    o->opts["--radius"] =
        sub->add_option("--radius", o->radius, "circle: ring radius; head_on, crossing: half the trip, m")->type_name("R");
    o->opts["--seed"] = sub->add_option("--seed", o->seed, "random: seed")->type_name("S");
    o->opts["--box"] = sub->add_option("--box", o->box, "random: half side of the square, m")->type_name("M");
    o->opts["--spacing"] =
        sub->add_option("--spacing", o->spacing, "random: minimum distance between starts (and targets), m")->type_name("M");
    o->opts["--duration"] = sub->add_option("--duration", o->duration, "Robot time of the run, s")->type_name("S");
    o->opts["--control-period"] =
        sub->add_option("--control-period", o->period, "Control period, s (default 0.1)")->type_name("S");
    o->opts["--controller"] = sub->add_option("--controller", o->controller, "Wheel controller")
                                  ->check(CLI::IsMember(control::wheel_controller_names()));
    o->opts["--name"] = sub->add_option("--name", o->name, "Scenario name");
    sub->add_option("-o,--output", o->output, "Output file (default: stdout)")->type_name("FILE");
    sub->footer("Example: mrca scenario circle --robots 8 --radius 3 -o circle8.json && mrca run circle8.json\n");
    return {sub, [o] { return run_scenario(*o); }};
}

}  // namespace mrca::app
