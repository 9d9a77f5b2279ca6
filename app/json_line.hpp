// One flat JSON object written as a single compact line, keys in insertion
// order. Written by hand (not with nlohmann) because the collision unit's
// 68-bit products do not fit any nlohmann number type, yet must appear as
// plain JSON integers. Keys are fixed identifiers: no escaping is needed.
#pragma once

#include <cstdint>
#include <string>

#include "tlm/fixed/formats.hpp"

namespace mrca::app {

class JsonLine {
  public:
    JsonLine& num(const char* key, int64_t v) { return raw(key, std::to_string(v)); }
    JsonLine& wide(const char* key, fixed::Wide v) { return raw(key, fixed::to_string(v)); }
    JsonLine& flag(const char* key, bool v) { return raw(key, v ? "true" : "false"); }
    // The finished object, e.g. {"xnew":4925,"overflow":false}.
    std::string str() const { return "{" + body_ + "}"; }

  private:
    JsonLine& raw(const char* key, const std::string& value) {
        if (!body_.empty()) body_ += ',';
        body_ += '"';
        body_ += key;
        body_ += "\":";
        body_ += value;
        return *this;
    }
    std::string body_;
};

}  // namespace mrca::app
