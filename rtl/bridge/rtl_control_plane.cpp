#include "rtl/bridge/rtl_control_plane.hpp"

#include <array>
#include <cstring>
#include <stdexcept>

#include "tlm/protocol/axis_extension.hpp"
#include "tlm/system/step_payload.hpp"

namespace mrca::rtl {

using sc_core::sc_time;
using sc_core::SC_ZERO_TIME;

RtlControlPlane::RtlControlPlane(const sc_core::sc_module_name& name, std::size_t robots,
                                 const golden::ControllerParams& params, const system::ArchitectureConfig& arch,
                                 protocol::MemoryManager* mm, std::unique_ptr<ControlPins> pins)
    : ThreadedTarget(name),
      robots_(robots),
      params_(params),
      arch_(arch),
      clock_(arch.clock_ns, sc_core::SC_NS),
      mm_(mm),
      pins_(std::move(pins)),
      slots_(robots_ == 0 || robots_ > pins_->slots() ? 0 : pins_->channel_slots(robots_)),
      channels_(slots_ * kControlChannelCount) {
    if (slots_ == 0)
        throw std::invalid_argument(std::to_string(robots_) + " robots: the RTL scheduler holds 1.." +
                                    std::to_string(pins_->slots()));
    const bool shared = arch.controllers != 0;
    for (std::size_t r = 0; r < slots_; ++r) {
        for (system::ControlChannel c : system::kControlChannels) {
            const std::size_t p = static_cast<std::size_t>(c);
            const std::string nm = (shared ? "controller" : "robot") + std::to_string(r) + "_" + system::to_string(c);
            sockets_.push_back(std::make_unique<Socket>(nm.c_str()));
            sockets_.back()->register_nb_transport_bw(this, &RtlControlPlane::nb_transport_bw,
                                                      static_cast<int>(r * kControlChannelCount + p));
            Channel& ch = channel(r, p);
            ch.request_bytes = pins_->request_bytes(static_cast<ControlChannel>(p));
            ch.request_monitor = AxisMonitor(std::string(this->name()) + "." + nm + " request");
            ch.result_monitor = AxisMonitor(std::string(this->name()) + "." + nm + " result");
        }
    }
}

RtlControlPlane::~RtlControlPlane() = default;

uint64_t RtlControlPlane::protocol_violations() const {
    uint64_t n = 0;
    for (const Channel& ch : channels_) n += ch.request_monitor.violation_count() + ch.result_monitor.violation_count();
    return n;
}

void RtlControlPlane::check(AxisMonitor& m, uint64_t before) {
    if (m.violation_count() > before) SC_REPORT_ERROR(name(), ("AXI4-Stream: " + m.violations().back()).c_str());
}

tlm::tlm_initiator_socket<>& RtlControlPlane::port(std::size_t robot, system::ControlChannel c) {
    return *sockets_.at(robot * kControlChannelCount + static_cast<std::size_t>(c));
}

tlm::tlm_sync_enum RtlControlPlane::nb_transport_bw(int id, tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase,
                                                    sc_time& delay) {
    Channel& ch = channels_.at(static_cast<std::size_t>(id));
    const sc_time at = sc_core::sc_time_stamp() + delay;
    if (phase == tlm::END_REQ || phase == tlm::BEGIN_RESP) {
        if (ch.request == &gp && !ch.accepted) {  // BEGIN_RESP implies END_REQ
            ch.accepted = true;
            ch.accepted_at = at;
        }
    }
    if (phase == tlm::BEGIN_RESP) {
        // The RTL controllers keep result TREADY high, so the model takes the
        // result at the first edge after it arrives: END_RESP goes out now,
        // annotated to that edge, as the TLM controller's does (its delay is
        // one clock). Sent at the edge instead, after that edge's other
        // activity, it freed the unit a delta after a contested pool's grant
        // had seen it busy (docs/bridge.md "The control plane").
        const sc_time::value_type p = clock_.value();
        const sc_time take = sc_time::from_value((at.value() / p + 1) * p);
        ch.responses.push_back({&gp, at, take});
        phase = tlm::END_RESP;
        delay = take - sc_core::sc_time_stamp();
        return tlm::TLM_UPDATED;
    }
    if (phase != tlm::END_REQ) {
        SC_REPORT_ERROR(name(), (std::string("illegal phase on the backward path: ") + phase.get_name()).c_str());
        return tlm::TLM_COMPLETED;
    }
    return tlm::TLM_ACCEPTED;
}

void RtlControlPlane::run_edge(const sc_time& e, uint64_t ops[kControlChannelCount]) {
    // 1. The beats the model showed after the previous edge go out now.
    for (std::size_t r = 0; r < slots_; ++r) {
        for (std::size_t p = 0; p < kControlChannelCount; ++p) {
            Channel& ch = channel(r, p);
            if (ch.request == nullptr || ch.issued) continue;
            ch.issued = true;
            tlm::tlm_phase phase = tlm::BEGIN_REQ;
            sc_time delay = SC_ZERO_TIME;
            tlm::tlm_generic_payload& gp = *ch.request;
            const tlm::tlm_sync_enum s = (*sockets_[r * kControlChannelCount + p])->nb_transport_fw(gp, phase, delay);
            if (s == tlm::TLM_UPDATED) {
                // A response on the return path: its END_RESP is a call of its own.
                if (nb_transport_bw(static_cast<int>(r * kControlChannelCount + p), gp, phase, delay) ==
                    tlm::TLM_UPDATED)
                    (*sockets_[r * kControlChannelCount + p])->nb_transport_fw(gp, phase, delay);
            } else if (s == tlm::TLM_COMPLETED) {
                phase = tlm::BEGIN_RESP;
                nb_transport_bw(static_cast<int>(r * kControlChannelCount + p), gp, phase, delay);
            }
        }
    }
    // 2. Let every other process finish time e (END_REQs of those beats,
    // responses). This is the only process that waits for that.
    while (sc_core::sc_pending_activity_at_current_time()) wait(SC_ZERO_TIME);

    // 3. The pins for edge e.
    const uint64_t edge = pins_->cycles();
    for (std::size_t r = 0; r < slots_; ++r) {
        for (std::size_t p = 0; p < kControlChannelCount; ++p) {
            Channel& ch = channel(r, p);
            const ControlChannel port = static_cast<ControlChannel>(p);
            const bool ready = ch.request != nullptr && ch.accepted && ch.accepted_at <= e;
            pins_->set_request_ready(r, port, ready);
            const bool valid = pins_->request_valid(r, port);
            ch.request_taken = ready && valid;
            // The oldest response that came before e (a unit freed at e by
            // its END_RESP may already have sent the next one, for e + 1).
            const bool show = !ch.responses.empty() && ch.responses.front().at < e;
            const uint8_t* result = show ? ch.responses.front().gp->get_data_ptr() + ch.request_bytes : nullptr;
            pins_->set_result(r, port, show, result);
            // The protocol at the pins, every edge: the model's requests and
            // the results this transactor drives.
            uint64_t before = ch.request_monitor.violation_count();
            if (valid) {
                std::array<uint8_t, 64> beat{};
                uint16_t tuser = 0;
                bool tlast = false;
                pins_->read_request(r, port, beat.data(), tuser, tlast);
                ch.request_monitor.sample(edge, true, ready, beat.data(), ch.request_bytes, tuser, tlast);
            } else {
                ch.request_monitor.sample(edge, false, ready, nullptr, 0, 0, false);
            }
            check(ch.request_monitor, before);
            before = ch.result_monitor.violation_count();
            ch.result_taken = show && pins_->result_ready(r, port);
            if (show && !ch.result_taken && e >= ch.responses.front().take)
                SC_REPORT_ERROR(name(), ("slot " + std::to_string(r) + " " + system::to_string(port) +
                                         ": result TREADY low (the RTL controllers keep it high; END_RESP went out "
                                         "for this edge)")
                                            .c_str());
            ch.result_monitor.sample(edge, show, ch.result_taken, result,
                                     show ? pins_->result_bytes(port) : 0, static_cast<uint16_t>(r), true);
            check(ch.result_monitor, before);
        }
    }
    for (std::size_t r = 0; r < slots_; ++r) {
        for (std::size_t p = 0; p < kControlChannelCount; ++p) {
            Channel& ch = channel(r, p);
            if (ch.request_taken) {
                ++ops[p];
                ch.request = nullptr;  // its response comes on the backward path
                ch.issued = ch.accepted = false;
            }
            if (!ch.result_taken) continue;
            // Taken at e (its END_RESP, annotated to e, went out with BEGIN_RESP).
            tlm::tlm_generic_payload& gp = *ch.responses.front().gp;
            ch.responses.pop_front();
            if (!gp.is_response_ok())
                SC_REPORT_ERROR(name(), (std::string("slot ") + std::to_string(r) + " " +
                                         system::to_string(static_cast<system::ControlChannel>(p)) +
                                         ": transaction failed: " + gp.get_response_string())
                                            .c_str());
            gp.release();
        }
    }
    // 4. The edge.
    pins_->tick(static_cast<uint64_t>(e.value()));

    // New beats, to go out at the next edge.
    for (std::size_t r = 0; r < slots_; ++r) {
        for (std::size_t p = 0; p < kControlChannelCount; ++p) {
            Channel& ch = channel(r, p);
            const ControlChannel port = static_cast<ControlChannel>(p);
            if (ch.request != nullptr || !pins_->request_valid(r, port)) continue;
            const std::size_t response_bytes = pins_->result_bytes(port);
            tlm::tlm_generic_payload* gp = mm_->allocate(ch.request_bytes + response_bytes);
            gp->acquire();
            uint16_t tuser = 0;
            bool tlast = true;
            pins_->read_request(r, port, gp->get_data_ptr(), tuser, tlast);
            protocol::AxisExtension* ext = gp->get_extension<protocol::AxisExtension>();
            ext->tuser = tuser;
            ext->tlast = tlast;
            ch.request = gp;
            ch.issued = ch.accepted = false;
        }
    }
}

void RtlControlPlane::serve(tlm::tlm_generic_payload& gp) {
    const std::size_t n = robots_;
    const std::size_t req = n * system::kStateBytes, resp = n * system::kCommandBytes;
    if (system::refuse_step(name(), gp, n, watchdog_trips_)) return;
    const sc_time start = sc_core::sc_time_stamp();
    {  // the step is taken at the first edge at or after its arrival
        const sc_time::value_type p = clock_.value(), now = start.value();
        const sc_time edge = sc_time::from_value((now + p - 1) / p * p);
        if (edge > start) wait(edge - start);
    }
    const uint64_t selector_cordic_before = selector_cordic_calls_ ? selector_cordic_calls_() : 0;
    pins_->set_step(true, gp.get_data_ptr(), n, static_cast<uint64_t>(sc_core::sc_time_stamp().value()));
    if (!pins_->step_ready()) SC_REPORT_ERROR(name(), "the RTL scheduler is not idle at a step");

    uint64_t ops[kControlChannelCount] = {};
    const sc_time watchdog = clock_ * static_cast<double>(arch_.watchdog_cycles);
    sc_time e = sc_core::sc_time_stamp();
    for (bool first = true;; first = false) {
        run_edge(e, ops);
        if (first) pins_->set_step(false, nullptr, n, 0);
        if (pins_->commands_valid()) break;
        if (e - start >= watchdog) {
            ++watchdog_trips_;
            system::watchdog_trip(name(), gp, steps_, static_cast<uint64_t>((e - start) / clock_),
                                  arch_.watchdog_cycles);
            return;
        }
        wait(clock_);
        e = sc_core::sc_time_stamp();
    }

    // The commands handshake(s): the scheduler is idle after them.
    uint16_t prediction_overflows = 0;
    pins_->take_commands(gp.get_data_ptr() + req, n, prediction_overflows, static_cast<uint64_t>((e + clock_).value()),
                         static_cast<uint64_t>(clock_.value()));

    system::StepRecord rec;
    rec.latency_cycles = static_cast<uint64_t>((e - start) / clock_);
    golden::StepCounters& k = rec.counters;
    k.um_ops = ops[static_cast<std::size_t>(ControlChannel::um)];
    k.cd_ops = ops[static_cast<std::size_t>(ControlChannel::cd)];
    k.vs_ops = ops[static_cast<std::size_t>(ControlChannel::vs)];
    k.cordic_ops = ops[static_cast<std::size_t>(ControlChannel::translate)] + ops[static_cast<std::size_t>(ControlChannel::rotate)];
    if (selector_cordic_calls_) k.cordic_ops += selector_cordic_calls_() - selector_cordic_before;
    k.overflows = prediction_overflows;
    system::count_commands(system::unpack_commands(gp.get_data_ptr() + req, resp), k);
    steps_.push_back(rec);
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace mrca::rtl
