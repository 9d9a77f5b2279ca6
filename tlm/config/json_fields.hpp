// Strict reading of JSON objects whose fields are raw integers of the
// accelerator's formats (docs/design.md, Number formats), shared by the parameter file
// (params_json) and the `mrca eval` input lines.
//
// Strict means: every unknown key, wrong type or out-of-range value is an
// error naming the field's path (e.g. `robots[2].vx`), never a silent
// default or a silent conversion. In particular a float is not an integer
// (1.0 included), a boolean is not an integer, and an integer is not a
// boolean.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace mrca::config {

// A bad configuration or input value. what() is one line: "FIELD: PROBLEM"
// (or just PROBLEM when the error concerns the whole document).
class ConfigError : public std::runtime_error {
  public:
    ConfigError(std::string field, std::string problem);
    const std::string& field() const { return field_; }
    const std::string& problem() const { return problem_; }

  private:
    std::string field_;
    std::string problem_;
};

// Path of a member: join("cordic", "iterations") = "cordic.iterations";
// join("", "t") = "t". Keys that are not plain identifiers are JSON-quoted,
// so that a message always stays on one printable line.
std::string join(const std::string& path, const std::string& key);
// Path of an array element: index("robots", 2) = "robots[2]".
std::string index(const std::string& path, std::size_t i);

// A short one-line rendering of a JSON value for messages ("got 1.5").
std::string describe(const nlohmann::json& v);

// Parses one JSON document from text. Unlike nlohmann's default, a key that
// appears twice in one object is an error (the second would silently win).
// Throws ConfigError: syntax errors have an empty field.
nlohmann::json parse_strict(const std::string& text);

// Whether object v has a key that is not in `allowed`: then the first such
// key, and `allowed` as a list for the message ("a, b, c").
bool first_unknown_key(const nlohmann::json& v, std::initializer_list<const char*> allowed, std::string& key,
                       std::string& allowed_list);

// Reads the members of one JSON object, checking each against its format.
class Fields {
  public:
    // Throws unless v is an object. path names v in messages ("" = the root).
    Fields(const nlohmann::json& v, std::string path);

    // Every key of the object must be one of `allowed`.
    void only(std::initializer_list<const char*> allowed) const;

    bool has(const char* key) const;
    // A required integer in [lo, hi].
    int64_t integer(const char* key, int64_t lo, int64_t hi) const;
    // The same, or `fallback` when the key is absent.
    int64_t integer_or(const char* key, int64_t lo, int64_t hi, int64_t fallback) const;
    bool boolean(const char* key) const;
    std::string string(const char* key) const;
    // A required member of any type (for nested objects and arrays).
    const nlohmann::json& member(const char* key) const;
    // Path of a member, for messages about it.
    std::string path(const char* key) const { return join(path_, key); }

    // The formats of formats.hpp, as raw integers.
    int16_t int16(const char* key) const { return static_cast<int16_t>(integer(key, INT16_MIN, INT16_MAX)); }
    uint16_t uint16(const char* key) const { return static_cast<uint16_t>(integer(key, 0, UINT16_MAX)); }
    uint32_t uint32(const char* key) const { return static_cast<uint32_t>(integer(key, 0, UINT32_MAX)); }

  private:
    const nlohmann::json& v_;
    std::string path_;
};

// Checks one integer value (not a member): throws ConfigError naming `path`.
int64_t integer_value(const nlohmann::json& v, const std::string& path, int64_t lo, int64_t hi);

}  // namespace mrca::config
