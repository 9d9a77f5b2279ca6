#include "env/world/physics.hpp"

#include <stdexcept>

#include "env/world/kinematic_world.hpp"
#include "env/world/ode_physics.hpp"

namespace mrca::world {

WorldKind parse_world_kind(const std::string& name) {
    if (name == "ode") return WorldKind::ode;
    if (name == "kinematic") return WorldKind::kinematic;
    throw std::invalid_argument("'" + name + "' is not a world (ode, kinematic)");
}

const char* to_string(WorldKind kind) { return kind == WorldKind::ode ? "ode" : "kinematic"; }

std::vector<std::string> world_kind_names() { return {"ode", "kinematic"}; }

std::unique_ptr<Physics> make_physics(WorldKind kind, double step_s, control::WheelControllerKind wheels) {
    if (kind == WorldKind::kinematic) return std::make_unique<KinematicWorld>(step_s);
    WorldParams wp;
    wp.step_s = step_s;
    return std::make_unique<OdePhysics>(wp, wheels);
}

}  // namespace mrca::world
