// SystemC owns main(); its sc_main runs the GoogleTest cases. Run one case
// per process (ctest does, through gtest_discover_tests): SystemC elaborates
// once per process, so a second case that builds modules would fail.
#include <gtest/gtest.h>

#include <cstdlib>

#include <systemc>

namespace {
// Before main(): SystemC prints its banner unless this is set, and the banner
// would clutter every test's output and the build's test discovery.
const int kQuietBanner = setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 0);
}  // namespace

int sc_main(int argc, char* argv[]) {
    (void)kQuietBanner;
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
