// An architecture document the loader must refuse, for gtest: a
// config::ConfigError whose message names `field` (default CORDIC
// parameters, as the shipped files are read).
#pragma once

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tlm/config/json_fields.hpp"
#include "tlm/golden/cordic.hpp"
#include "tlm/system/architecture.hpp"

namespace mrca::test {

inline void expect_architecture_refused(const std::string& text, const std::string& field) {
    try {
        system::architecture_from_json(nlohmann::json::parse(text), golden::CordicParams{});
        ADD_FAILURE() << text << " was accepted";
    } catch (const config::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
}

}  // namespace mrca::test
