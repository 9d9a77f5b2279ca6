// ProtocolChecker: it must catch what it claims to catch, or the clean runs
// of the other tests prove nothing. A hand-driven initiator breaks the base
// protocol on purpose.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <systemc>
#include <tlm_utils/simple_initiator_socket.h>

#include "tlm/protocol/memory_manager.hpp"
#include "tlm/protocol/protocol_checker.hpp"
#include "tlm/protocol/timed_target.hpp"
#include "tlm_bench.hpp"

using namespace mrca;
using namespace mrca::protocol;
using mrca::test::Runner;
using sc_core::SC_ZERO_TIME;

namespace {

// Sends whatever the test tells it to; answers BEGIN_RESP with TLM_COMPLETED.
struct RawInitiator : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<RawInitiator> socket;
    explicit RawInitiator(const sc_core::sc_module_name& n) : sc_core::sc_module(n), socket("socket") {
        socket.register_nb_transport_bw(this, &RawInitiator::bw);
    }
    tlm::tlm_sync_enum send(tlm::tlm_generic_payload& gp, tlm::tlm_phase phase) {
        sc_core::sc_time d = SC_ZERO_TIME;
        return socket->nb_transport_fw(gp, phase, d);
    }
    tlm::tlm_sync_enum bw(tlm::tlm_generic_payload&, tlm::tlm_phase& phase, sc_core::sc_time&) {
        return phase == tlm::BEGIN_RESP ? tlm::TLM_COMPLETED : tlm::TLM_ACCEPTED;
    }
};

bool mentions(const std::vector<std::string>& v, const std::string& what) {
    for (const auto& s : v) {
        if (s.find(what) != std::string::npos) return true;
    }
    return false;
}

struct Bench {
    Bench() : raw("raw"), check("check"), unit("unit", UnitTiming{}, 14, 9, test::update_unit_compute()) {
        raw.socket.bind(check.target_socket);
        check.initiator_socket.bind(unit.socket);
    }
    RawInitiator raw;
    ProtocolChecker check;
    TimedTarget unit;
};

}  // namespace

TEST(ProtocolChecker, FlagsBeginReqBeforeTheEndReqOfThePreviousRequest) {
    Bench b;
    MemoryManager mm;
    Runner run("run", [&] {
        tlm::tlm_generic_payload* a = mm.allocate(23);
        tlm::tlm_generic_payload* c = mm.allocate(23);
        a->acquire();
        c->acquire();
        b.raw.send(*a, tlm::BEGIN_REQ);
        b.raw.send(*c, tlm::BEGIN_REQ);  // illegal: no END_REQ for a yet
        sc_core::wait(1, sc_core::SC_US);
        a->release();
        c->release();
    });
    sc_core::sc_start();
    EXPECT_TRUE(mentions(b.check.violations(), "BEGIN_REQ before END_REQ")) << b.check.violations().size();
}

TEST(ProtocolChecker, FlagsEndRespForAResponseThatIsNotOpenAndBeatsWithoutTlast) {
    Bench b;
    MemoryManager mm;
    Runner run("run", [&] {
        tlm::tlm_generic_payload* a = mm.allocate(23);
        a->acquire();
        a->get_extension<AxisExtension>()->tlast = false;
        b.raw.send(*a, tlm::BEGIN_REQ);
        sc_core::wait(1, sc_core::SC_US);  // the raw initiator completed the response on BEGIN_RESP
        tlm::tlm_generic_payload* stray = mm.allocate(23);
        stray->acquire();
        b.raw.send(*stray, tlm::END_RESP);  // never requested
        a->release();
    });
    sc_core::sc_report_handler::set_actions("mrca/protocol/timed_target", sc_core::SC_ERROR, sc_core::SC_LOG);
    sc_core::sc_start();
    EXPECT_TRUE(mentions(b.check.violations(), "TLAST clear"));
    EXPECT_TRUE(mentions(b.check.violations(), "END_RESP of a transaction that was never requested"));
}

TEST(ProtocolChecker, LegalSequenceWithoutMemoryManagerPassesCleanAndRecordsEveryPhase) {
    Bench b;
    std::vector<uint8_t> buf(23, 0);
    AxisExtension* ext = new AxisExtension(5, true);
    tlm::tlm_generic_payload gp;  // no mm: nobody may acquire it
    gp.set_extension(ext);
    Runner run("run", [&] {
        gp.set_command(tlm::TLM_WRITE_COMMAND);
        gp.set_data_ptr(buf.data());
        gp.set_data_length(23);
        gp.set_streaming_width(23);
        b.raw.send(gp, tlm::BEGIN_REQ);
        sc_core::wait(1, sc_core::SC_US);
    });
    sc_core::sc_start();
    EXPECT_TRUE(b.check.violations().empty()) << b.check.violations().front();
    ASSERT_EQ(b.check.log().size(), 3u) << "BEGIN_REQ, END_REQ, BEGIN_RESP (completed by return)";
    EXPECT_EQ(b.check.log()[0].phase, tlm::BEGIN_REQ);
    EXPECT_EQ(b.check.log()[1].phase, tlm::END_REQ);
    EXPECT_EQ(b.check.log()[2].phase, tlm::BEGIN_RESP);
    EXPECT_EQ(b.check.log()[2].tuser, 5);
    EXPECT_TRUE(gp.is_response_ok());
}
