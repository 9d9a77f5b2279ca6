#include "env/scenario/scenario_json.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "env/scenario/validate.hpp"
#include "tlm/config/json_fields.hpp"

namespace mrca::scenario {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

std::string idx(const std::string& path, std::size_t i) { return config::index(path, i); }
std::string got(const json& v) { return ", got " + config::describe(v); }

// One JSON object and the fields read from it, with the path for messages.
class Object {
  public:
    Object(const json& v, std::string path) : v_(v), path_(std::move(path)) {
        if (!v_.is_object()) throw ScenarioError(path_, "expected a JSON object" + got(v_));
    }

    void only(std::initializer_list<const char*> allowed) const {
        std::string key, list;
        if (config::first_unknown_key(v_, allowed, key, list))
            throw ScenarioError(config::join(path_, key), "unknown field (expected one of: " + list + ")");
    }
    bool has(const char* key) const { return v_.contains(key); }
    std::string path(const char* key) const { return config::join(path_, key); }
    const json& member(const char* key) const {
        auto it = v_.find(key);
        if (it == v_.end()) throw ScenarioError(path(key), "missing");
        return *it;
    }

    double number(const char* key) const { return number_value(member(key), path(key)); }
    std::string string(const char* key) const {
        const json& v = member(key);
        if (!v.is_string()) throw ScenarioError(path(key), "expected a string" + got(v));
        return v.get<std::string>();
    }
    int64_t integer(const char* key, int64_t lo, int64_t hi) const {
        const json& v = member(key);
        // A float (even 1.0) or a boolean is not an id.
        if (v.is_number_integer()) {
            if (v.is_number_unsigned()) {
                const auto u = v.get<uint64_t>();
                if (u <= static_cast<uint64_t>(hi)) return static_cast<int64_t>(u);
            } else {
                const auto s = v.get<int64_t>();
                if (s >= lo && s <= hi) return s;
            }
        }
        throw ScenarioError(path(key), "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                           "]" + got(v));
    }
    uint64_t unsigned_integer(const char* key) const {
        const json& v = member(key);
        if (!v.is_number_unsigned())
            throw ScenarioError(path(key), "expected an integer in [0, 18446744073709551615]" + got(v));
        return v.get<uint64_t>();
    }
    Eigen::Vector2d pair(const char* key, const char* what) const {
        const json& v = member(key);
        if (!v.is_array() || v.size() != 2)
            throw ScenarioError(path(key), std::string("expected ") + what + ", an array of 2 numbers" + got(v));
        return {number_value(v[0], idx(path(key), 0)), number_value(v[1], idx(path(key), 1))};
    }

    static double number_value(const json& v, const std::string& path) {
        if (!v.is_number()) throw ScenarioError(path, "expected a number" + got(v));
        const double d = v.get<double>();
        // JSON cannot spell NaN or infinity, but a number too large for a
        // double, or a document built in code, can still carry one.
        if (!std::isfinite(d)) throw ScenarioError(path, number_text(d) + " is not a finite number");
        return d;
    }

  private:
    const json& v_;
    std::string path_;
};

RobotSpec robot_from_json(const json& v, const std::string& path) {
    Object o(v, path);
    o.only({"id", "start", "target", "heading_deg", "velocity", "accel"});
    RobotSpec r;
    r.id = static_cast<int>(o.integer("id", 0, 65535));
    r.start = o.pair("start", "[x, y]");
    r.target = o.pair("target", "[x, y]");
    if (o.has("heading_deg")) r.heading_deg = o.number("heading_deg");
    if (o.has("velocity")) r.velocity = o.pair("velocity", "[vx, vy]");
    if (o.has("accel")) r.accel = o.pair("accel", "[ax, ay]");
    return r;
}

ordered_json pair_json(const Eigen::Vector2d& v) { return ordered_json::array({v.x(), v.y()}); }

ordered_json to_ordered(const Scenario& s) {
    ordered_json j;
    j["name"] = s.name;
    j["duration_s"] = s.duration_s;
    j["control_period_s"] = s.control_period_s;
    if (s.seed) j["seed"] = *s.seed;
    j["wheel_controller"] = control::to_string(s.wheel_controller);
    ordered_json robots = ordered_json::array();
    for (const RobotSpec& r : s.robots) {
        ordered_json o;
        o["id"] = r.id;
        o["start"] = pair_json(r.start);
        o["target"] = pair_json(r.target);
        if (r.heading_deg) o["heading_deg"] = *r.heading_deg;
        if (r.velocity) o["velocity"] = pair_json(*r.velocity);
        if (r.accel) o["accel"] = pair_json(*r.accel);
        robots.push_back(std::move(o));
    }
    j["robots"] = std::move(robots);
    // The accelerator object is opaque here: copied through its text.
    if (!s.accelerator.is_null()) j["accelerator"] = ordered_json::parse(s.accelerator.dump());
    return j;
}

}  // namespace

Scenario from_json(const json& doc) {
    Object o(doc, "");
    o.only({"name", "duration_s", "control_period_s", "robots", "accelerator", "seed", "wheel_controller"});
    Scenario s;
    s.name = o.string("name");
    s.duration_s = o.number("duration_s");
    s.control_period_s = o.number("control_period_s");
    if (o.has("seed")) s.seed = o.unsigned_integer("seed");
    if (o.has("wheel_controller")) {
        const std::string name = o.string("wheel_controller");
        try {
            s.wheel_controller = control::parse_wheel_controller(name);
        } catch (const std::invalid_argument& e) {
            throw ScenarioError(o.path("wheel_controller"), e.what());
        }
    }
    const json& robots = o.member("robots");
    if (!robots.is_array()) throw ScenarioError("robots", "expected an array of robots" + got(robots));
    for (std::size_t i = 0; i < robots.size(); ++i) s.robots.push_back(robot_from_json(robots[i], idx("robots", i)));
    if (o.has("accelerator")) {
        const json& a = o.member("accelerator");
        if (!a.is_object()) throw ScenarioError("accelerator", "expected a JSON object" + got(a));
        s.accelerator = a;
    }
    validate(s);
    return s;
}

Scenario parse(const std::string& text) {
    json doc;
    try {
        doc = config::parse_strict(text);  // rejects keys given twice
    } catch (const config::ConfigError& e) {
        throw ScenarioError(e.field(), e.problem());
    }
    return from_json(doc);
}

Scenario load(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw ScenarioError(path, "cannot read: is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ScenarioError(path, std::string("cannot read: ") + std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw ScenarioError(path, "cannot read: I/O error");
    return parse(text.str());
}

json to_json(const Scenario& s) { return json::parse(to_ordered(s).dump()); }

std::string to_text(const Scenario& s) { return to_ordered(s).dump(2) + "\n"; }

void save(const Scenario& s, const std::string& path) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw ScenarioError(path, std::string("cannot write: ") + std::strerror(errno));
    out << to_text(s);
    out.close();
    if (!out) throw ScenarioError(path, "cannot write: I/O error");
}

}  // namespace mrca::scenario
