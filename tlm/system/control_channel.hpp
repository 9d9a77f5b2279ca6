// A robot controller's five channels towards the unit pools, in the order
// the RTL scheduler numbers its ports (rtl/src/scheduler.v). No SystemC
// here: the Verilated control plane's pins (rtl/bridge/control_pins.hpp)
// index by it too.
#pragma once

#include <cstddef>

namespace mrca::system {

enum class ControlChannel { um, cd, vs, translate, rotate };
constexpr ControlChannel kControlChannels[] = {ControlChannel::um, ControlChannel::cd, ControlChannel::vs,
                                               ControlChannel::translate, ControlChannel::rotate};
constexpr std::size_t kControlChannelCount = sizeof(kControlChannels) / sizeof(kControlChannels[0]);
// "um", "cd", "vs", "translate", "rotate".
const char* to_string(ControlChannel c);

}  // namespace mrca::system
