#include "app/rtl_options.hpp"

#include <stdexcept>
#include <vector>

#include "app/options.hpp"

namespace mrca::app {

std::string rtl_names_text(const std::string& last_separator) {
    const std::vector<std::string>& names = rtl::rtl_block_names();
    std::string text;
    for (std::size_t k = 0; k < names.size(); ++k)
        text += (k == 0 ? "" : k + 1 == names.size() ? last_separator : ", ") + names[k];
    return text;
}

std::shared_ptr<rtl::RtlWaveforms> load_waveforms(const std::string& trace_rtl) {
    if (trace_rtl.empty()) return nullptr;
    try {
        return std::make_shared<rtl::RtlWaveforms>(trace_rtl);
    } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
    }
}

RtlSwap load_rtl_swap(const std::string& list, const std::string& trace_rtl, const system::ArchitectureConfig& arch,
                      const golden::ControllerParams& params) {
    RtlSwap s;
    s.arch = arch;
    s.params = params;
    if (list.empty()) {
        if (!trace_rtl.empty()) throw UsageError("--trace-rtl needs --rtl LIST (only Verilated blocks have signals)");
        return s;
    }
    try {
        s.choice = rtl::parse_rtl_list(list);
        rtl::check_rtl_supported(s.choice, arch, params);
    } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
    }
    s.waves = load_waveforms(trace_rtl);
    return s;
}

void RtlSwap::check_robots(std::size_t n) const {
    try {
        rtl::check_rtl_robots(choice, arch, params, n);
    } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
    }
}

std::string RtlSwap::waves_written() const {
    if (!waves || waves->files().empty()) return "";
    const auto& f = waves->files();
    return std::to_string(f.size()) + " RTL waveform" + (f.size() == 1 ? "" : "s") + ": " + f.front() +
           (f.size() > 1 ? " ... " + f.back() : "");
}

}  // namespace mrca::app
