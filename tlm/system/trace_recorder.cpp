#include "tlm/system/trace_recorder.hpp"

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace mrca::system {

int TraceRecorder::pid_of(const std::string& kind) {
    auto it = pids_.find(kind);
    if (it != pids_.end()) return it->second;
    const int pid = static_cast<int>(pids_.size()) + 1;
    pids_.emplace(kind, pid);
    return pid;
}

int TraceRecorder::tid_of(int pid, const std::string& instance) {
    auto key = std::make_pair(pid, instance);
    auto it = tids_.find(key);
    if (it != tids_.end()) return it->second;
    const int tid = static_cast<int>(tids_.size()) + 1;
    tids_.emplace(key, tid);
    return tid;
}

void TraceRecorder::record(const std::string& kind, const std::string& instance, const std::string& name,
                           uint64_t start_ps, uint64_t duration_ps, int robot) {
    if (!enabled_) return;
    const int pid = pid_of(kind);
    events_.push_back({pid, tid_of(pid, instance), name, start_ps, duration_ps, robot});
}

std::string TraceRecorder::to_json() const {
    using nlohmann::json;
    json events = json::array();
    for (const auto& [kind, pid] : pids_)
        events.push_back({{"ph", "M"}, {"name", "process_name"}, {"pid", pid}, {"tid", 0}, {"args", {{"name", kind}}}});
    for (const auto& [key, tid] : tids_)
        events.push_back({{"ph", "M"}, {"name", "thread_name"}, {"pid", key.first}, {"tid", tid},
                          {"args", {{"name", key.second}}}});
    for (const Event& e : events_) {
        // Trace-event timestamps are microseconds; keep picosecond precision as fractions.
        json ev = {{"ph", "X"}, {"name", e.name}, {"pid", e.pid}, {"tid", e.tid},
                   {"ts", static_cast<double>(e.start_ps) / 1e6}, {"dur", static_cast<double>(e.duration_ps) / 1e6}};
        if (e.robot >= 0) ev["args"] = {{"robot", e.robot}};
        events.push_back(std::move(ev));
    }
    return json{{"traceEvents", events}, {"displayTimeUnit", "ns"}}.dump();
}

void TraceRecorder::write(const std::string& path) const {
    std::ofstream out(path);
    if (!out) throw std::runtime_error(path + ": cannot write the trace");
    out << to_json() << '\n';
    if (!out) throw std::runtime_error(path + ": write error");
}

}  // namespace mrca::system
