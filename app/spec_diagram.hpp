// The block diagram of an architecture for `mrca spec` (docs/spec.md): a
// Graphviz graph drawn from the architecture file itself (which units, private
// or pooled behind an arbiter, how many, their timing), so that the picture
// is the configuration the package was generated for.
#pragma once

#include <string>

#include "tlm/system/architecture.hpp"

namespace mrca::app::spec {

// The graph in Graphviz's dot language, for `robots` robots (controllers
// drawn: the first two and the last, the others elided).
std::string architecture_dot(const system::ArchitectureConfig& a, unsigned robots, const std::string& policy);

}  // namespace mrca::app::spec
