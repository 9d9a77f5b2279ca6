#include "env/control/wheel_controller.hpp"

#include <stdexcept>

#include "env/control/smooth_controller.hpp"
#include "env/control/turn_then_drive.hpp"

namespace mrca::control {

WheelControllerKind parse_wheel_controller(const std::string& name) {
    if (name == "smooth") return WheelControllerKind::smooth;
    if (name == "turn_then_drive") return WheelControllerKind::turn_then_drive;
    throw std::invalid_argument("unknown wheel controller \"" + name + "\" (expected smooth or turn_then_drive)");
}

const char* to_string(WheelControllerKind kind) {
    switch (kind) {
        case WheelControllerKind::smooth: return "smooth";
        case WheelControllerKind::turn_then_drive: return "turn_then_drive";
    }
    return "?";
}

std::vector<std::string> wheel_controller_names() { return {"smooth", "turn_then_drive"}; }

std::unique_ptr<WheelController> make_wheel_controller(WheelControllerKind kind, const world::RobotModel& model) {
    switch (kind) {
        case WheelControllerKind::smooth: return std::make_unique<SmoothController>(model);
        case WheelControllerKind::turn_then_drive: return std::make_unique<TurnThenDrive>(model);
    }
    throw std::invalid_argument("unknown wheel controller kind");
}

}  // namespace mrca::control
