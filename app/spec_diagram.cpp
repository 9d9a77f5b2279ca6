#include "app/spec_diagram.hpp"

#include <sstream>
#include <vector>

namespace mrca::app::spec {

namespace {

struct Kind {
    const char* id;     // node id prefix
    const char* label;  // what the unit is
    const char* channel;  // the controller's request channel
    const system::UnitConfig* u;
};

std::string timing(const system::UnitConfig& u) {
    return u.micro_architecture + ", latency " + std::to_string(u.latency) + ", II " + std::to_string(u.ii);
}

}  // namespace

std::string architecture_dot(const system::ArchitectureConfig& a, unsigned robots, const std::string& policy) {
    const unsigned n = robots == 0 ? 1 : robots;
    // The controllers drawn: 0, 1, ..., n-1 (at most three, the gap marked).
    std::vector<unsigned> shown;
    for (unsigned i = 0; i < n && i < 2; ++i) shown.push_back(i);
    if (n > 2) shown.push_back(n - 1);
    const Kind kinds[] = {{"um", "update unit", "um", &a.update_unit},
                          {"cd", "collision unit", "cd", &a.collision_unit},
                          {"vs", "velocity selector (own CORDIC cores)", "vs", &a.velocity_selector},
                          {"cordic", "CORDIC (translate + rotate)", "cordic", &a.cordic}};
    std::ostringstream o;
    o << "digraph accelerator {\n"
      << "  graph [rankdir=LR, fontname=\"Helvetica\", fontsize=11, nodesep=0.25, ranksep=0.6, label=\""
      << "architecture " << a.name << ", " << n << " robots, policy " << policy << ", clock " << a.clock_ns
      << " ns\", labelloc=t];\n"
      << "  node [shape=box, style=rounded, fontname=\"Helvetica\", fontsize=10];\n"
      << "  edge [fontname=\"Helvetica\", fontsize=9];\n"
      << "  host [label=\"host / bridge\", shape=box, style=dashed];\n"
      << "  scheduler [label=\"scheduler\\ntarget checker (" << a.scheduler_cycles
      << " cycles), barrier\\n(all predicted), commands\"];\n"
      << "  host -> scheduler [label=\"s_axis_step\\n(n x 144-bit states)\"];\n"
      << "  scheduler -> host [label=\"m_axis_commands\\n(n x 80-bit commands)\"];\n";
    for (std::size_t k = 0; k < shown.size(); ++k) {
        const unsigned i = shown[k];
        o << "  rc" << i << " [label=\"robot_controller " << i << "\"];\n"
          << "  scheduler -> rc" << i << " [dir=both, label=\"start / pred_done\"];\n";
        if (k + 1 < shown.size() && shown[k + 1] != i + 1)
            o << "  gap" << i << " [label=\"... " << shown[k + 1] - i - 1 << " more\", shape=plaintext];\n"
              << "  scheduler -> gap" << i << " [style=dotted, arrowhead=none];\n";
    }
    for (const Kind& kd : kinds) {
        const system::UnitConfig& u = *kd.u;
        const unsigned units = u.units(n);
        if (u.mapping == system::Mapping::shared) {
            o << "  arb_" << kd.id << " [label=\"pool_arbiter\\n" << n << " clients, " << units
              << (units == 1 ? " unit" : " units") << "\", shape=box, style=\"rounded,filled\", fillcolor=\"#eeeeee\"];\n"
              << "  pool_" << kd.id << " [label=\"" << units << " x " << kd.label << "\\nshared pool\\n" << timing(u)
              << "\", shape=box3d];\n"
              << "  arb_" << kd.id << " -> pool_" << kd.id << " [dir=both];\n";
            for (unsigned i : shown) o << "  rc" << i << " -> arb_" << kd.id << " [dir=both, label=\"" << kd.channel << "\"];\n";
        } else {
            for (unsigned i : shown) {
                o << "  " << kd.id << i << " [label=\"" << (units == 1 ? "" : std::to_string(units) + " x ") << kd.label
                  << "\\nrobot " << i << (units > 1 ? ", unit_dispatch" : "") << "\\n" << timing(u) << "\""
                  << (units > 1 ? ", shape=box3d" : "") << "];\n"
                  << "  rc" << i << " -> " << kd.id << i << " [dir=both, label=\"" << kd.channel << "\"];\n";
            }
        }
    }
    o << "}\n";
    return o.str();
}

}  // namespace mrca::app::spec
