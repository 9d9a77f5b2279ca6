#include "tlm/system/trace_recorder.hpp"

#include <algorithm>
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
    // Slots per track: events in start order (longer first on ties, so a
    // span that starts with another holds it), each into the lowest slot
    // whose last event has ended by its start.
    std::vector<std::size_t> order(events_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const Event &x = events_[a], &y = events_[b];
        if (x.tid != y.tid) return x.tid < y.tid;
        if (x.start_ps != y.start_ps) return x.start_ps < y.start_ps;
        return x.duration_ps > y.duration_ps;
    });
    std::vector<int> slot_of(events_.size(), 0);
    std::map<int, std::vector<uint64_t>> slot_ends;  // tid -> end of each slot's last event
    for (const std::size_t i : order) {
        const Event& e = events_[i];
        std::vector<uint64_t>& ends = slot_ends[e.tid];
        std::size_t s = 0;
        while (s < ends.size() && ends[s] > e.start_ps) ++s;
        if (s == ends.size()) ends.push_back(0);
        ends[s] = e.start_ps + e.duration_ps;
        slot_of[i] = static_cast<int>(s);
    }
    // Slot 0 keeps the instance's tid; further slots get tids after all of them.
    int next_tid = static_cast<int>(tids_.size()) + 1;
    std::map<std::pair<int, int>, int> slot_tid;  // (tid, slot) -> tid
    json events = json::array();
    for (const auto& [kind, pid] : pids_)
        events.push_back({{"ph", "M"}, {"name", "process_name"}, {"pid", pid}, {"tid", 0}, {"args", {{"name", kind}}}});
    for (const auto& [key, tid] : tids_) {
        const std::size_t slots = slot_ends.count(tid) > 0 ? slot_ends.at(tid).size() : 1;
        for (std::size_t s = 0; s < slots; ++s) {
            const int t = s == 0 ? tid : next_tid++;
            slot_tid[{tid, static_cast<int>(s)}] = t;
            const std::string name = s == 0 ? key.second : key.second + " #" + std::to_string(s);
            events.push_back({{"ph", "M"}, {"name", "thread_name"}, {"pid", key.first}, {"tid", t},
                              {"args", {{"name", name}}}});
            // Keeps an instance's slots together, in slot order, in the viewer.
            events.push_back({{"ph", "M"}, {"name", "thread_sort_index"}, {"pid", key.first}, {"tid", t},
                              {"args", {{"sort_index", tid * 1024 + static_cast<int>(s)}}}});
        }
    }
    for (std::size_t i = 0; i < events_.size(); ++i) {
        const Event& e = events_[i];
        // Trace-event timestamps are microseconds; keep picosecond precision as fractions.
        json ev = {{"ph", "X"}, {"name", e.name}, {"pid", e.pid}, {"tid", slot_tid.at({e.tid, slot_of[i]})},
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
