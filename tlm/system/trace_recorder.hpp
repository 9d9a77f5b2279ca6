// Transaction trace in Chrome/Perfetto trace-event JSON (opens in
// ui.perfetto.dev and chrome://tracing): one complete ("X") event per
// transaction, pid = block kind, tid = unit instance, both named through
// metadata events so the viewer shows "collision_unit / cd3".
// A pipelined or shared unit has several transactions in flight at once;
// complete events on one track must nest, which overlapping ones do not, so
// each instance gets one track per in-flight slot ("cd3", "cd3 #1", ...):
// a transaction takes the lowest slot free at its start.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace mrca::system {

class TraceRecorder {
  public:
    // One transaction on unit `instance` of block `kind`: start and duration
    // in picoseconds of simulated time; `robot` is the TUSER id (-1: none).
    void record(const std::string& kind, const std::string& instance, const std::string& name,
                uint64_t start_ps, uint64_t duration_ps, int robot);

    std::size_t size() const { return events_.size(); }
    bool enabled() const { return enabled_; }
    void set_enabled(bool on) { enabled_ = on; }

    // Writes the whole trace; throws std::runtime_error naming the path on failure.
    void write(const std::string& path) const;
    std::string to_json() const;

  private:
    struct Event {
        int pid, tid;
        std::string name;
        uint64_t start_ps, duration_ps;
        int robot;
    };
    int pid_of(const std::string& kind);
    int tid_of(int pid, const std::string& instance);

    bool enabled_ = true;
    std::map<std::string, int> pids_;
    std::map<std::pair<int, std::string>, int> tids_;
    std::vector<Event> events_;
};

}  // namespace mrca::system
