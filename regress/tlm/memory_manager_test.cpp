// MemoryManager and AxisExtension: reference counting per the TLM-2.0 rules,
// payloads and their buffers are reused, and every component in the path
// gives its references back, so the pool does not grow with traffic.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include <systemc>

#include "tlm/protocol/axis_extension.hpp"
#include "tlm/protocol/memory_manager.hpp"
#include "tlm/protocol/round_robin_arbiter.hpp"
#include "tlm/protocol/timed_initiator.hpp"
#include "tlm/protocol/timed_target.hpp"
#include "tlm_bench.hpp"

using namespace mrca;
using namespace mrca::protocol;
using mrca::test::Runner;

namespace {
UnitTiming timing(unsigned latency, unsigned ii) {
    UnitTiming t;
    t.latency = latency;
    t.ii = ii;
    return t;
}
}  // namespace

TEST(MemoryManager, PayloadReturnsToThePoolWhenTheLastReferenceIsReleased) {
    MemoryManager mm;
    tlm::tlm_generic_payload* gp = mm.allocate(23);
    EXPECT_EQ(gp->get_ref_count(), 0) << "allocate hands out count 0; the initiator acquires";
    EXPECT_TRUE(gp->has_mm());
    gp->acquire();  // initiator
    gp->acquire();  // a target keeping it past nb_transport
    EXPECT_EQ(mm.in_use(), 1u);
    gp->release();
    EXPECT_EQ(mm.available(), 0u) << "still referenced";
    gp->release();
    EXPECT_EQ(mm.available(), 1u);
    EXPECT_EQ(mm.in_use(), 0u);
    EXPECT_EQ(mm.created(), 1u);
}

TEST(MemoryManager, ReusedPayloadIsResetForTheStreamConvention) {
    MemoryManager mm;
    tlm::tlm_generic_payload* gp = mm.allocate(9);
    gp->acquire();
    std::fill(gp->get_data_ptr(), gp->get_data_ptr() + 9, 0xAB);
    gp->set_response_status(tlm::TLM_OK_RESPONSE);
    gp->set_command(tlm::TLM_READ_COMMAND);
    gp->get_extension<AxisExtension>()->tuser = 7;
    gp->get_extension<AxisExtension>()->tlast = false;
    gp->release();

    tlm::tlm_generic_payload* again = mm.allocate(11);
    EXPECT_EQ(again, gp) << "the pooled payload is reused";
    EXPECT_EQ(mm.created(), 1u);
    EXPECT_EQ(again->get_data_length(), 11u);
    EXPECT_EQ(again->get_streaming_width(), 11u);
    EXPECT_EQ(again->get_command(), tlm::TLM_WRITE_COMMAND);
    EXPECT_EQ(again->get_address(), 0u);
    EXPECT_EQ(again->get_byte_enable_ptr(), nullptr);
    EXPECT_EQ(again->get_response_status(), tlm::TLM_INCOMPLETE_RESPONSE);
    for (unsigned i = 0; i < 11; ++i) EXPECT_EQ(again->get_data_ptr()[i], 0) << "byte " << i;
    const AxisExtension* ext = axis_of(*again);
    ASSERT_NE(ext, nullptr);
    EXPECT_EQ(ext->tuser, 0);
    EXPECT_TRUE(ext->tlast);
}

TEST(MemoryManager, FreeOfAForeignPayloadIsReported) {
    MemoryManager mm;
    MemoryManager other;
    tlm::tlm_generic_payload* gp = other.allocate(4);
    EXPECT_THROW(mm.free(gp), sc_core::sc_report);
}

TEST(AxisExtension, CloneAndCopyFromCarryTuserAndTlast) {
    AxisExtension a(42, true);
    tlm::tlm_extension_base* c = a.clone();
    const auto* b = dynamic_cast<const AxisExtension*>(c);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->tuser, 42);
    EXPECT_TRUE(b->tlast);
    c->free();  // extensions are deleted through free()
    AxisExtension d(1, false);
    d.copy_from(a);
    EXPECT_EQ(d.tuser, 42);
    EXPECT_TRUE(d.tlast);
    // deep_copy_from of a payload copies the extension too.
    MemoryManager mm;
    tlm::tlm_generic_payload* x = mm.allocate(4);
    tlm::tlm_generic_payload* y = mm.allocate(4);
    x->get_extension<AxisExtension>()->tuser = 9;
    y->deep_copy_from(*x);
    EXPECT_EQ(axis_of(*y)->tuser, 9);
}

TEST(MemoryManager, PoolDoesNotGrowOver10000TransactionsThroughArbiterAndUnits) {
    MemoryManager mm;  // shared by both clients
    TimedInitiator c0("c0", &mm);
    TimedInitiator c1("c1", &mm);
    RoundRobinArbiter arb("arb", 2, 2);
    TimedTarget u0("u0", timing(4, 1), 14, 9, test::update_unit_compute());
    TimedTarget u1("u1", timing(7, 2), 14, 9, test::update_unit_compute());
    c0.socket.bind(arb.client_socket(0));
    c1.socket.bind(arb.client_socket(1));
    arb.unit_socket(0).bind(u0.socket);
    arb.unit_socket(1).bind(u1.socket);
    std::size_t created_after_warmup = 0;
    auto body = [&](TimedInitiator& c, uint16_t id) {
        std::mt19937_64 rng(id);
        std::vector<golden::UpdateUnitIn> in(8);
        std::vector<golden::UpdateUnitOut> out(8);
        for (int batch = 0; batch < 625; ++batch) {  // 625 x 8 = 5,000 per client
            for (auto& v : in) v = test::random_update_in(rng);
            c.call_batch(in.data(), out.data(), in.size(), id);
            if (batch == 10 && id == 0) created_after_warmup = mm.created();
        }
    };
    Runner r0("r0", [&] { body(c0, 0); });
    Runner r1("r1", [&] { body(c1, 1); });
    sc_core::sc_start();
    EXPECT_EQ(mm.allocations(), 10000u);
    EXPECT_EQ(mm.in_use(), 0u) << "every reference was released";
    EXPECT_EQ(mm.created(), created_after_warmup) << "no growth after warm-up";
    EXPECT_LE(mm.created(), 16u) << "at most the payloads in flight at once";
    EXPECT_EQ(u0.stats().completed + u1.stats().completed, 10000u);
}

TEST(MemoryManager, SingleInitiatorSerialTrafficUsesOnePayload) {
    TimedInitiator init("init");
    TimedTarget unit("unit", timing(2, 2), 14, 9, test::update_unit_compute());
    init.socket.bind(unit.socket);
    Runner run("run", [&] {
        for (int i = 0; i < 10000; ++i) (void)init.call(golden::UpdateUnitIn{}, 0);
    });
    sc_core::sc_start();
    EXPECT_EQ(init.memory_manager().created(), 1u);
    EXPECT_EQ(init.memory_manager().in_use(), 0u);
    EXPECT_EQ(init.memory_manager().allocations(), 10000u);
}
