#include "env/world/contact_log.hpp"

#include <algorithm>

namespace mrca::world {

void ContactMonitor::robot_contact(int a, int b, double depth_m, double t_s) {
    const std::pair<int, int> key = std::minmax(a, b);  // a copy: minmax returns references
    auto it = open_.find(key);
    if (it == open_.end()) {
        ContactEvent e;
        e.robot_a = key.first;
        e.robot_b = key.second;
        e.start_s = t_s;
        log_.events.push_back(e);
        it = open_.emplace(key, log_.events.size() - 1).first;
    }
    ContactEvent& e = log_.events[it->second];
    e.last_s = t_s;
    e.max_depth_m = std::max(e.max_depth_m, depth_m);
    ++e.joints;
    ++log_.robot_contact_joints;
    log_.max_depth_m = std::max(log_.max_depth_m, depth_m);
}

void ContactMonitor::end_step(double t_s) {
    for (auto it = open_.begin(); it != open_.end();) {
        ContactEvent& e = log_.events[it->second];
        // Strictly longer than the debounce: with debounce 0 an event closes on
        // the first step without a joint.
        if (t_s - e.last_s > debounce_s_) {
            e.open = false;
            it = open_.erase(it);
        } else {
            ++it;
        }
    }
}

}  // namespace mrca::world
