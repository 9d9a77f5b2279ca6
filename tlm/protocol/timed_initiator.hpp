// The initiator side of an AXI4-Stream unit, for an SC_THREAD of a
// controller: issues transactions the approximately-timed way (base
// protocol, 4 phases) and blocks the calling thread until their responses.
//
//   auto out = um.call(golden::UpdateUnitIn{...}, robot_id);   // one beat
//   um.call_batch(in, out, n, robot_id);   // n beats back-to-back: each
//       BEGIN_REQ follows the previous END_REQ (one request in flight per
//       socket, as the base protocol requires), then all responses are
//       awaited, so a pipelined unit (II 1) stays full.
//
// Every payload comes from a MemoryManager and carries an AxisExtension
// (TUSER = robot id, TLAST = 1). A response is taken at BEGIN_RESP: its
// bytes are copied out and END_RESP is sent (after end_resp_delay, default
// 0) on the forward path. Several threads may share one initiator: they take
// turns on the request channel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/peq_with_cb_and_phase.h>
#include <tlm_utils/simple_initiator_socket.h>

#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/direct_pool.hpp"
#include "tlm/protocol/memory_manager.hpp"

namespace mrca::protocol {

struct AxisRequest {
    axis::Bytes tdata;   // the request beats (axis::pack)
    uint16_t tuser = 0;  // robot id
};

struct InitiatorStats {
    uint64_t transactions = 0;  // responses received
    uint64_t errors = 0;        // responses with an error status
    // Round trip: BEGIN_REQ sent -> BEGIN_RESP received.
    sc_core::sc_time total_latency = sc_core::SC_ZERO_TIME;
    sc_core::sc_time max_latency = sc_core::SC_ZERO_TIME;
};

class TimedInitiator : public sc_core::sc_module {
  public:
    tlm_utils::simple_initiator_socket<TimedInitiator> socket;

    // mm: the payload pool to use; nullptr makes a private one.
    explicit TimedInitiator(const sc_core::sc_module_name& name, MemoryManager* mm = nullptr);

    // One transaction; returns the response bytes (response_bytes of them).
    // Call from an SC_THREAD. An error response is reported as SC_ERROR.
    axis::Bytes transport(const axis::Bytes& request, std::size_t response_bytes, uint16_t tuser);
    // Several transactions back-to-back; responses in request order.
    std::vector<axis::Bytes> transport_batch(const std::vector<AxisRequest>& requests, std::size_t response_bytes);

    // Typed forms: In is a request struct of axis::UnitTraits.
    template <class In>
    typename axis::UnitTraits<In>::Out call(const In& in, uint16_t tuser);
    template <class In>
    void call_batch(const In* in, typename axis::UnitTraits<In>::Out* out, std::size_t n, uint16_t tuser);
    // The same with beat i's TUSER tusers[i] (a controller serving several robots).
    template <class In>
    void call_batch_tagged(const In* in, typename axis::UnitTraits<In>::Out* out, std::size_t n,
                           const uint16_t* tusers);

    // How long this initiator takes to accept a response (END_RESP is
    // annotated with it). Models a slow consumer; default 0.
    void set_end_resp_delay(const sc_core::sc_time& d) { end_resp_delay_ = d; }
    // A master that presents one beat per clock (an AXI4-Stream channel):
    // a batch's next BEGIN_REQ goes out no earlier than `spacing` after the
    // previous END_REQ (the handshake edge). Default 0: at once.
    void set_beat_spacing(const sc_core::sc_time& spacing) { beat_spacing_ = spacing; }
    // Answer BEGIN_RESP with TLM_COMPLETED on the return path instead of a
    // separate END_RESP call (same timing when end_resp_delay is 0).
    void set_complete_on_begin_resp(bool on) { complete_on_begin_resp_ = on; }

    // An error response is an SC_ERROR by default (a unit bound to the wrong
    // block is a bug); a caller that handles failures itself (the world port,
    // whose steps may time out) turns that off and reads stats().errors.
    void set_errors_are_fatal(bool on) { errors_are_fatal_ = on; }
    const std::string& last_error() const { return last_error_; }

    const InitiatorStats& stats() const { return stats_; }
    MemoryManager& memory_manager() { return *mm_; }

    // Time this initiator's calls by the closed form of the private pool it
    // is the only client of (direct_pool.hpp) instead of beat by beat; the
    // same times, values and statistics. Refused (false, the beat-level path
    // stays) unless the beat spacing is at least the pool's clock and the
    // END_RESP delay at most it. Call during elaboration.
    bool set_direct_pool(DirectPool* pool);
    bool direct() const { return direct_ != nullptr; }

  private:
    // How one batch's requests are written into their payloads and its
    // responses read out of them: the typed calls pack and unpack in place,
    // without intermediate byte vectors.
    class BatchIo {
      public:
        virtual std::size_t request_bytes(std::size_t i) const = 0;
        virtual void write_request(std::size_t i, uint8_t* out) const = 0;
        virtual uint16_t tuser(std::size_t i) const = 0;
        virtual void read_response(std::size_t i, const uint8_t* in, std::size_t n) = 0;
        // The typed request and response of beat i (nullptr: bytes only).
        virtual const void* typed_request(std::size_t) const { return nullptr; }
        virtual void* typed_response(std::size_t) { return nullptr; }
        virtual std::type_index request_type() const { return std::type_index(typeid(void)); }

      protected:
        ~BatchIo() = default;
    };
    template <class In>
    class TypedIo;
    class BytesIo;
    struct Slot {
        tlm::tlm_generic_payload* gp = nullptr;
        std::size_t request_bytes = 0;
        BatchIo* io = nullptr;
        std::size_t index = 0;  // in the batch
        std::size_t* outstanding = nullptr;  // the batch's responses still to come
        sc_core::sc_time issued;
        bool request_done = false;
        bool response_done = false;
        bool completed_by_return = false;  // no END_RESP to send
    };
    class SlotExtension;

    tlm::tlm_sync_enum nb_transport_bw(tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase,
                                       sc_core::sc_time& delay);
    void peq_callback(tlm::tlm_generic_payload& gp, const tlm::tlm_phase& phase);
    void run_batch(std::size_t n, std::size_t response_bytes, BatchIo& io);
    void run_direct(std::size_t n, std::size_t response_bytes, BatchIo& io);
    void run_slots(Slot* slots, std::size_t n, std::size_t response_bytes, BatchIo& io);
    void issue(Slot& slot, std::size_t response_bytes);
    void end_request(Slot& slot);
    void begin_response(Slot& slot);
    Slot& slot_of(tlm::tlm_generic_payload& gp);
    void count_round_trip(const sc_core::sc_time& latency);  // one response's statistics

    std::unique_ptr<MemoryManager> own_mm_;
    MemoryManager* mm_;
    tlm_utils::peq_with_cb_and_phase<TimedInitiator> peq_;
    bool request_busy_ = false;
    sc_core::sc_event changed_;
    sc_core::sc_time end_resp_delay_ = sc_core::SC_ZERO_TIME;
    sc_core::sc_time beat_spacing_ = sc_core::SC_ZERO_TIME;
    sc_core::sc_time last_end_request_ = sc_core::SC_ZERO_TIME;
    bool complete_on_begin_resp_ = false;
    bool errors_are_fatal_ = true;
    std::string last_error_;
    InitiatorStats stats_;
    DirectPool* direct_ = nullptr;
    bool direct_busy_ = false;        // a thread is in a direct call
    std::vector<uint8_t> scratch_;    // a direct beat's request and response
};

template <class In>
class TimedInitiator::TypedIo final : public BatchIo {
  public:
    using Traits = axis::UnitTraits<In>;
    using Out = typename Traits::Out;
    TypedIo(const In* in, Out* out, uint16_t tuser, const uint16_t* tusers = nullptr)
        : in_(in), out_(out), tuser_(tuser), tusers_(tusers), bytes_(bytes()) {}
    static std::size_t bytes() {
        static const std::size_t n = axis::request_bytes(Traits::unit);  // a table search: once
        return n;
    }
    static std::size_t response_bytes() {
        static const std::size_t n = axis::response_bytes(Traits::unit);
        return n;
    }
    std::size_t request_bytes(std::size_t) const override { return bytes_; }
    void write_request(std::size_t i, uint8_t* out) const override { axis::pack_into(in_[i], out); }
    uint16_t tuser(std::size_t i) const override { return tusers_ != nullptr ? tusers_[i] : tuser_; }
    void read_response(std::size_t i, const uint8_t* in, std::size_t n) override { out_[i] = Traits::unpack_out(in, n); }
    const void* typed_request(std::size_t i) const override { return &in_[i]; }
    void* typed_response(std::size_t i) override { return &out_[i]; }
    std::type_index request_type() const override { return std::type_index(typeid(In)); }

  private:
    const In* in_;
    Out* out_;
    uint16_t tuser_;
    const uint16_t* tusers_;  // per beat, or nullptr: tuser_ for all
    std::size_t bytes_;
};

template <class In>
typename axis::UnitTraits<In>::Out TimedInitiator::call(const In& in, uint16_t tuser) {
    typename axis::UnitTraits<In>::Out out;
    call_batch(&in, &out, 1, tuser);
    return out;
}

template <class In>
void TimedInitiator::call_batch(const In* in, typename axis::UnitTraits<In>::Out* out, std::size_t n,
                                uint16_t tuser) {
    TypedIo<In> io(in, out, tuser);
    run_batch(n, TypedIo<In>::response_bytes(), io);
}

template <class In>
void TimedInitiator::call_batch_tagged(const In* in, typename axis::UnitTraits<In>::Out* out, std::size_t n,
                                       const uint16_t* tusers) {
    TypedIo<In> io(in, out, 0, tusers);
    run_batch(n, TypedIo<In>::response_bytes(), io);
}

}  // namespace mrca::protocol
