// Transaction trace in Chrome/Perfetto trace-event JSON (opens in
// ui.perfetto.dev and chrome://tracing): one complete ("X") event per
// transaction, pid = block kind, tid = unit instance, both named through
// metadata events so the viewer shows "collision_unit / cd3".
// A pipelined or shared unit has several transactions in flight at once;
// complete events on one track must nest, which overlapping ones do not, so
// each instance gets one track per in-flight slot ("cd3", "cd3 #1", ...):
// a transaction takes the lowest slot free at its start.
// Recording is per transaction, so it is cheap: a unit's observer holds its
// Track, an event is 32 bytes, and the JSON is streamed out at the end
// rather than built as a document.
// The file does not depend on the order in which the simulation reports
// transactions (a private pool's closed form reports a batch at its issue,
// the beat-level path each at its response): pids number the block kinds and
// tids the instances in the order their tracks were made (elaboration), and
// events are written in order of start, then pid, tid, duration and robot.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace mrca::system {

class TraceRecorder {
  public:
    // One unit instance of a block kind; the recorder owns it (the pointer
    // stays valid for the recorder's life).
    struct Track {
        int pid = 0, tid = 0;  // from 1, in the order tracks are made
    };
    Track* track(const std::string& kind, const std::string& instance);

    // One transaction on `t`, named by its kind: start and duration in
    // picoseconds of simulated time; `robot` is the TUSER id (-1: none).
    void record(Track& t, uint64_t start_ps, uint64_t duration_ps, int robot);

    std::size_t size() const { return events_.size(); }
    bool enabled() const { return enabled_; }
    void set_enabled(bool on) { enabled_ = on; }

    // Writes the whole trace; throws std::runtime_error naming the path on failure.
    void write(const std::string& path) const;
    std::string to_json() const;
    void write_json(std::ostream& out) const;

  private:
    struct Event {
        int pid, tid;
        uint64_t start_ps, duration_ps;
        int robot;
    };
    int pid_of(const std::string& kind);

    bool enabled_ = true;
    std::deque<Track> tracks_;
    std::map<std::string, int> pids_;
    std::map<std::pair<int, std::string>, int> tids_;  // (pid, instance) -> tid
    std::vector<std::string> kinds_;  // pid - 1 -> kind: an event's name
    std::vector<Event> events_;
};

}  // namespace mrca::system
