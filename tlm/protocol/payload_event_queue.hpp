// tlm_utils::peq_with_get with the same behaviour, without its std::multimap:
// transactions come out in time order, those of one time in the order they
// were notified, and the event is notified exactly as peq_with_get notifies
// it (so every process runs in the same delta cycles as before). The
// multimap allocated and freed a tree node per transaction, and the timed
// model puts every transaction through two or three of these queues.
// Storage is a vector used as a queue from `head_`: nearly every insertion
// goes at the back (times only grow), and the space is reused once drained.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include <systemc>

namespace mrca::protocol {

template <class PAYLOAD>
class PayloadEventQueue : public sc_core::sc_object {
  public:
    explicit PayloadEventQueue(const char* name) : sc_core::sc_object(name) {}

    void notify(PAYLOAD& trans, const sc_core::sc_time& t) {
        insert(t + sc_core::sc_time_stamp(), &trans);
        event_.notify(t);
    }
    void notify(PAYLOAD& trans) {
        insert(sc_core::sc_time_stamp(), &trans);
        event_.notify();  // immediate
    }

    // Call until it returns nullptr.
    PAYLOAD* get_next_transaction() {
        if (head_ == entries_.size()) return nullptr;
        const sc_core::sc_time now = sc_core::sc_time_stamp();
        if (entries_[head_].time <= now) {
            PAYLOAD* trans = entries_[head_].trans;
            if (++head_ == entries_.size()) {
                entries_.clear();
                head_ = 0;
            }
            return trans;
        }
        event_.notify(entries_[head_].time - now);
        return nullptr;
    }

    sc_core::sc_event& get_event() { return event_; }

    void cancel_all() {
        entries_.clear();
        head_ = 0;
        event_.cancel();
    }

  private:
    struct Entry {
        sc_core::sc_time time;
        PAYLOAD* trans;
    };

    void insert(const sc_core::sc_time& when, PAYLOAD* trans) {
        // After every entry of the same time, as multimap::insert places it.
        if (head_ == entries_.size() || !(when < entries_.back().time)) {
            if (head_ >= 64 && head_ * 2 >= entries_.size()) compact();  // a queue that never drains
            entries_.push_back({when, trans});
            return;
        }
        if (head_ > 0) compact();
        const auto it = std::upper_bound(entries_.begin() + static_cast<std::ptrdiff_t>(head_), entries_.end(), when,
                                         [](const sc_core::sc_time& t, const Entry& e) { return t < e.time; });
        entries_.insert(it, {when, trans});
    }

    void compact() {
        entries_.erase(entries_.begin(), entries_.begin() + static_cast<std::ptrdiff_t>(head_));
        head_ = 0;
    }

    std::vector<Entry> entries_;
    std::size_t head_ = 0;  // entries_[head_..] are pending
    sc_core::sc_event event_;
};

}  // namespace mrca::protocol
