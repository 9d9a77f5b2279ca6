#include "tlm/system/trace_recorder.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

namespace mrca::system {

namespace {

// nlohmann's own formatting of a number or a string (the trace's bytes stay
// those of a dumped document), without building one.
std::string num(double x) { return nlohmann::json(x).dump(); }
std::string str(const std::string& s) { return nlohmann::json(s).dump(); }

}  // namespace

TraceRecorder::Track* TraceRecorder::track(const std::string& kind, const std::string& instance) {
    const int pid = pid_of(kind);
    auto key = std::make_pair(pid, instance);
    auto it = tids_.find(key);
    const int tid = it != tids_.end() ? it->second : static_cast<int>(tids_.size()) + 1;
    if (it == tids_.end()) tids_.emplace(key, tid);
    tracks_.push_back(Track{pid, tid});
    return &tracks_.back();
}

int TraceRecorder::pid_of(const std::string& kind) {
    auto it = pids_.find(kind);
    if (it != pids_.end()) return it->second;
    const int pid = static_cast<int>(pids_.size()) + 1;
    pids_.emplace(kind, pid);
    kinds_.push_back(kind);
    return pid;
}

void TraceRecorder::record(Track& t, uint64_t start_ps, uint64_t duration_ps, int robot) {
    if (!enabled_) return;
    events_.push_back({t.pid, t.tid, start_ps, duration_ps, robot});
}

std::string TraceRecorder::to_json() const {
    std::ostringstream s;
    write_json(s);
    return s.str();
}

// The document nlohmann would dump: objects with their keys in sorted order,
// no spaces.
void TraceRecorder::write_json(std::ostream& out) const {
    // Events in the file's order: start, pid, tid, duration, robot.
    std::vector<std::size_t> by_start(events_.size());
    for (std::size_t i = 0; i < by_start.size(); ++i) by_start[i] = i;
    std::sort(by_start.begin(), by_start.end(), [&](std::size_t a, std::size_t b) {
        const Event &x = events_[a], &y = events_[b];
        return std::tie(x.start_ps, x.pid, x.tid, x.duration_ps, x.robot) <
               std::tie(y.start_ps, y.pid, y.tid, y.duration_ps, y.robot);
    });
    // Only the kinds and instances that have events are named.
    std::vector<bool> pid_seen(pids_.size() + 1, false), tid_seen(tids_.size() + 1, false);
    for (const Event& e : events_) {
        pid_seen[static_cast<std::size_t>(e.pid)] = true;
        tid_seen[static_cast<std::size_t>(e.tid)] = true;
    }
    // Slots per track: events in start order (longer first on ties, so a
    // span that starts with another holds it), each into the lowest slot
    // whose last event has ended by its start.
    std::vector<std::size_t> order = by_start;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const Event &x = events_[a], &y = events_[b];
        if (x.tid != y.tid) return x.tid < y.tid;
        if (x.start_ps != y.start_ps) return x.start_ps < y.start_ps;
        return x.duration_ps > y.duration_ps;
    });
    std::vector<int> slot_of(events_.size(), 0);
    std::vector<std::vector<uint64_t>> slot_ends(tids_.size() + 1);  // tid -> end of each slot's last event
    for (const std::size_t i : order) {
        const Event& e = events_[i];
        std::vector<uint64_t>& ends = slot_ends[static_cast<std::size_t>(e.tid)];
        std::size_t s = 0;
        while (s < ends.size() && ends[s] > e.start_ps) ++s;
        if (s == ends.size()) ends.push_back(0);
        ends[s] = e.start_ps + e.duration_ps;
        slot_of[i] = static_cast<int>(s);
    }
    // Slot 0 keeps the instance's tid; further slots get tids after all of them.
    int next_tid = static_cast<int>(tids_.size()) + 1;
    std::vector<std::vector<int>> slot_tid(tids_.size() + 1);  // tid -> its slots' tids
    bool first = true;
    auto open = [&] {
        if (!first) out << ',';
        first = false;
    };
    out << "{\"displayTimeUnit\":\"ns\",\"traceEvents\":[";
    for (const auto& [kind, pid] : pids_) {
        if (!pid_seen[static_cast<std::size_t>(pid)]) continue;
        open();
        out << "{\"args\":{\"name\":" << str(kind) << "},\"name\":\"process_name\",\"ph\":\"M\",\"pid\":" << pid
            << ",\"tid\":0}";
    }
    for (const auto& [key, tid] : tids_) {
        if (!tid_seen[static_cast<std::size_t>(tid)]) continue;
        const std::vector<uint64_t>& ends = slot_ends[static_cast<std::size_t>(tid)];
        const std::size_t slots = ends.empty() ? 1 : ends.size();
        for (std::size_t s = 0; s < slots; ++s) {
            const int t = s == 0 ? tid : next_tid++;
            slot_tid[static_cast<std::size_t>(tid)].push_back(t);
            const std::string name = s == 0 ? key.second : key.second + " #" + std::to_string(s);
            open();
            out << "{\"args\":{\"name\":" << str(name) << "},\"name\":\"thread_name\",\"ph\":\"M\",\"pid\":"
                << key.first << ",\"tid\":" << t << '}';
            // Keeps an instance's slots together, in slot order, in the viewer.
            open();
            out << "{\"args\":{\"sort_index\":" << tid * 1024 + static_cast<int>(s)
                << "},\"name\":\"thread_sort_index\",\"ph\":\"M\",\"pid\":" << key.first << ",\"tid\":" << t << '}';
        }
    }
    std::vector<std::string> names;  // pid - 1 -> the kind, escaped
    for (const std::string& k : kinds_) names.push_back(str(k));
    for (const std::size_t i : by_start) {
        const Event& e = events_[i];
        open();
        out << '{';
        if (e.robot >= 0) out << "\"args\":{\"robot\":" << e.robot << "},";
        // Trace-event timestamps are microseconds; keep picosecond precision as fractions.
        out << "\"dur\":" << num(static_cast<double>(e.duration_ps) / 1e6)
            << ",\"name\":" << names[static_cast<std::size_t>(e.pid - 1)] << ",\"ph\":\"X\",\"pid\":" << e.pid
            << ",\"tid\":" << slot_tid[static_cast<std::size_t>(e.tid)][static_cast<std::size_t>(slot_of[i])]
            << ",\"ts\":" << num(static_cast<double>(e.start_ps) / 1e6) << '}';
    }
    out << "]}";
}

void TraceRecorder::write(const std::string& path) const {
    std::ofstream out(path);
    if (!out) throw std::runtime_error(path + ": cannot write the trace");
    write_json(out);
    out << '\n';
    if (!out) throw std::runtime_error(path + ": write error");
}

}  // namespace mrca::system
