// The contact monitor alone: how per-step contact joints become events.
#include <gtest/gtest.h>

#include "env/world/contact_log.hpp"

using mrca::world::ContactMonitor;

TEST(ContactMonitor, FirstJointOfAPairOpensOneEventWithOrderedPairAndDepth) {
    ContactMonitor m(0.0);
    m.robot_contact(3, 1, 0.002, 0.5);
    m.robot_contact(1, 3, 0.004, 0.5);  // a second point of the same pair, same step
    m.end_step(0.5);
    ASSERT_EQ(m.log().event_count(), 1u);
    const auto& e = m.log().events[0];
    EXPECT_EQ(e.robot_a, 1);
    EXPECT_EQ(e.robot_b, 3);
    EXPECT_DOUBLE_EQ(e.start_s, 0.5);
    EXPECT_DOUBLE_EQ(e.max_depth_m, 0.004);
    EXPECT_EQ(e.joints, 2u);
    EXPECT_EQ(m.log().robot_contact_joints, 2u);
    EXPECT_TRUE(e.open);
}

TEST(ContactMonitor, PairThatSeparatesAndMeetsAgainCountsTwoEvents) {
    ContactMonitor m(0.0);
    m.robot_contact(0, 1, 0.001, 0.001);
    m.end_step(0.001);
    m.end_step(0.002);  // apart
    m.robot_contact(0, 1, 0.001, 0.003);
    m.end_step(0.003);
    ASSERT_EQ(m.log().event_count(), 2u);
    EXPECT_FALSE(m.log().events[0].open);
    EXPECT_TRUE(m.log().events[1].open);
}

TEST(ContactMonitor, GapShorterThanTheDebounceKeepsOneEvent) {
    ContactMonitor m(0.02);
    m.robot_contact(0, 1, 0.001, 0.100);
    m.end_step(0.100);
    for (int k = 1; k <= 10; ++k) m.end_step(0.100 + 0.001 * k);  // 10 ms apart
    m.robot_contact(0, 1, 0.001, 0.111);
    m.end_step(0.111);
    EXPECT_EQ(m.log().event_count(), 1u);
    for (int k = 1; k <= 30; ++k) m.end_step(0.111 + 0.001 * k);  // 30 ms apart: closes
    EXPECT_FALSE(m.log().events[0].open);
}

TEST(ContactMonitor, FloorContactsAreCountedApartAndMakeNoEvent) {
    ContactMonitor m(0.0);
    m.floor_contact();
    m.floor_contact();
    m.end_step(0.0);
    EXPECT_EQ(m.log().event_count(), 0u);
    EXPECT_EQ(m.log().robot_contact_joints, 0u);
    EXPECT_EQ(m.log().floor_contact_joints, 2u);
}
