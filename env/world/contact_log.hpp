// Robot-robot contacts seen by the physics engine: the safety figure of a run
// (docs/world.md). The world feeds it, once per physics step, the robot
// pairs that produced ODE contact joints in that step; robot-floor contacts
// never reach it.
//
// An event is one episode of a pair touching: it opens on the first step the
// pair produces a contact joint and closes once the pair has produced none for
// `debounce_s` (so a resting or grinding contact that flickers between steps
// stays one event, while a pair that separates and meets again counts twice).
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace mrca::world {

struct ContactEvent {
    int robot_a = 0;           // world robot index (add_robot order), robot_a < robot_b
    int robot_b = 0;
    double start_s = 0.0;      // sim time of the first step with a contact joint
    double last_s = 0.0;       // sim time of the last step with a contact joint
    double max_depth_m = 0.0;  // deepest penetration ODE reported during the event
    uint64_t joints = 0;       // contact joints created during the event
    bool open = true;          // still touching (or within the debounce gap)
};

struct ContactLog {
    std::vector<ContactEvent> events;  // in order of start time, then pair
    uint64_t robot_contact_joints = 0; // robot-robot contact joints, whole run
    uint64_t floor_contact_joints = 0; // for diagnostics only: not a safety figure
    double max_depth_m = 0.0;          // over all robot-robot contacts

    std::size_t event_count() const { return events.size(); }
};

// Turns per-step pair observations into events. One job, no ODE: testable alone.
class ContactMonitor {
  public:
    explicit ContactMonitor(double debounce_s) : debounce_s_(debounce_s) {}

    // One contact joint between robots a and b (any order) at sim time t.
    void robot_contact(int a, int b, double depth_m, double t_s);
    void floor_contact() { ++log_.floor_contact_joints; }
    // Closes the events whose pair has been apart for longer than the debounce.
    void end_step(double t_s);

    const ContactLog& log() const { return log_; }

  private:
    double debounce_s_;
    ContactLog log_;
    std::map<std::pair<int, int>, std::size_t> open_;  // pair -> index in events
};

}  // namespace mrca::world
