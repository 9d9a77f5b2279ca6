#include "tlm/config/json_fields.hpp"

#include <cctype>
#include <set>
#include <vector>

namespace mrca::config {

using nlohmann::json;

namespace {

std::string compose(const std::string& field, const std::string& problem) {
    return field.empty() ? problem : field + ": " + problem;
}

bool plain_identifier(const std::string& key) {
    if (key.empty()) return false;
    for (unsigned char c : key) {
        if (!std::isalnum(c) && c != '_') return false;
    }
    return true;
}

std::string count(std::size_t n, const char* noun) {
    return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// nlohmann quotes the offending input bytes; keep the message printable ASCII.
std::string printable(std::string s) {
    for (char& c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u >= 0x7f) c = '?';
    }
    return s;
}

std::string range_text(int64_t lo, int64_t hi) {
    return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

std::string expected_integer(int64_t lo, int64_t hi) {
    return "expected an integer in " + range_text(lo, hi);
}

// Tracks where nlohmann's parser is, so that a duplicate key can be named by
// its full path. Each open object or array is one frame.
class DuplicateKeyCheck {
  public:
    bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
        switch (event) {
            case json::parse_event_t::object_start: frames_.push_back({false, 0, {}, {}}); break;
            case json::parse_event_t::array_start: frames_.push_back({true, 0, {}, {}}); break;
            case json::parse_event_t::key: on_key(parsed.get<std::string>()); break;
            case json::parse_event_t::value: element_done(); break;
            case json::parse_event_t::object_end:
            case json::parse_event_t::array_end:
                frames_.pop_back();
                element_done();
                break;
        }
        return true;
    }

  private:
    struct Frame {
        bool array;
        std::size_t next_index;
        std::set<std::string> keys;
        std::string key;
    };

    void on_key(const std::string& key) {
        Frame& f = frames_.back();
        if (!f.keys.insert(key).second) throw ConfigError(join(container_path(), key), "duplicate key");
        f.key = key;
    }
    // A value just completed: it was the next element if its parent is an array.
    void element_done() {
        if (!frames_.empty() && frames_.back().array) ++frames_.back().next_index;
    }
    // Path of the innermost open container.
    std::string container_path() const {
        std::string p;
        for (std::size_t i = 0; i + 1 < frames_.size(); ++i) {
            const Frame& f = frames_[i];
            p = f.array ? index(p, f.next_index) : join(p, f.key);
        }
        return p;
    }

    std::vector<Frame> frames_;
};

}  // namespace

ConfigError::ConfigError(std::string field, std::string problem)
    : std::runtime_error(compose(field, problem)), field_(std::move(field)), problem_(std::move(problem)) {}

std::string join(const std::string& path, const std::string& key) {
    std::string k = plain_identifier(key) ? key : json(key).dump(-1, ' ', true, json::error_handler_t::replace);
    return path.empty() ? k : path + "." + k;
}

std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string describe(const json& v) {
    // Containers are only summarised: dumping one could recurse as deep as
    // the input nests.
    if (v.is_array()) return "an array of " + count(v.size(), "element");
    if (v.is_object()) return "an object with " + count(v.size(), "key");
    // ASCII only and truncated: messages must stay one short line.
    std::string s = v.dump(-1, ' ', true, json::error_handler_t::replace);
    constexpr std::size_t kMax = 40;
    if (s.size() > kMax) s = s.substr(0, kMax) + "...";
    return s;
}

json parse_strict(const std::string& text) {
    try {
        return json::parse(text, DuplicateKeyCheck{});
    } catch (const json::exception& e) {
        // A syntax error, or a number too large for a double (out_of_range).
        // nlohmann's text is "[json.exception.parse_error.101] parse error at ...".
        std::string what = e.what();
        auto close = what.find("] ");
        if (close != std::string::npos) what = what.substr(close + 2);
        throw ConfigError("", "not valid JSON: " + printable(what));
    }
}

int64_t integer_value(const json& v, const std::string& path, int64_t lo, int64_t hi) {
    // Floats (even 1.0) and booleans are rejected: the inputs are raw integers.
    if (v.is_number_unsigned()) {
        uint64_t u = v.get<uint64_t>();
        if (hi >= 0 && u <= static_cast<uint64_t>(hi) && static_cast<int64_t>(u) >= lo)
            return static_cast<int64_t>(u);
    } else if (v.is_number_integer()) {
        int64_t s = v.get<int64_t>();
        if (s >= lo && s <= hi) return s;
    }
    throw ConfigError(path, expected_integer(lo, hi) + ", got " + describe(v));
}

Fields::Fields(const json& v, std::string path) : v_(v), path_(std::move(path)) {
    if (!v_.is_object()) throw ConfigError(path_, "expected a JSON object, got " + describe(v_));
}

bool first_unknown_key(const json& v, std::initializer_list<const char*> allowed, std::string& key,
                       std::string& allowed_list) {
    for (const auto& item : v.items()) {
        bool known = false;
        for (const char* a : allowed) known = known || item.key() == a;
        if (known) continue;
        allowed_list.clear();
        for (const char* a : allowed) allowed_list += (allowed_list.empty() ? "" : ", ") + std::string(a);
        key = item.key();
        return true;
    }
    return false;
}

void Fields::only(std::initializer_list<const char*> allowed) const {
    std::string key, list;
    if (first_unknown_key(v_, allowed, key, list))
        throw ConfigError(join(path_, key), "unknown key (expected one of: " + list + ")");
}

bool Fields::has(const char* key) const { return v_.contains(key); }

const json& Fields::member(const char* key) const {
    auto it = v_.find(key);
    if (it == v_.end()) throw ConfigError(path(key), "missing");
    return *it;
}

int64_t Fields::integer(const char* key, int64_t lo, int64_t hi) const {
    if (!has(key)) throw ConfigError(path(key), "missing (" + expected_integer(lo, hi) + ")");
    return integer_value(v_.at(key), path(key), lo, hi);
}

int64_t Fields::integer_or(const char* key, int64_t lo, int64_t hi, int64_t fallback) const {
    return has(key) ? integer(key, lo, hi) : fallback;
}

bool Fields::boolean(const char* key) const {
    const json& v = member(key);
    if (!v.is_boolean()) throw ConfigError(path(key), "expected true or false, got " + describe(v));
    return v.get<bool>();
}

std::string Fields::string(const char* key) const {
    const json& v = member(key);
    if (!v.is_string()) throw ConfigError(path(key), "expected a string, got " + describe(v));
    return v.get<std::string>();
}

}  // namespace mrca::config
