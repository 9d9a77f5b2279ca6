// The latency report of a run (report.json's body, summary.json's
// "accelerator"): per unit its transactions, busy and idle cycles and wait
// for acceptance; per arbiter its clients' arbitration wait; the step
// latencies (cycles and ns) and the selector counters. Read from the
// accelerator's pools and control plane at the current simulation time.
#pragma once

#include <nlohmann/json.hpp>

#include "tlm/system/accelerator.hpp"

namespace mrca::system {

nlohmann::ordered_json latency_report(const Accelerator& accelerator);

}  // namespace mrca::system
