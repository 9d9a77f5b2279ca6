// A pool of generic payloads for AXI4-Stream transactions (TLM-2.0 memory
// management, IEEE 1666-2011 section 14.5).
//
// Lifecycle, per the TLM-2.0 rules:
//   gp = mm.allocate(n);  gp->acquire();    the initiator takes the first reference
//   ... interconnects and targets acquire()/release() if they keep it ...
//   gp->release();                          the last release calls mm.free(gp)
// A freed payload keeps its data buffer's capacity and its AxisExtension, so
// steady traffic allocates nothing: created() stays at the largest number of
// payloads that were ever in flight at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <tlm>

#include "tlm/protocol/axis_extension.hpp"

namespace mrca::protocol {

class MemoryManager final : public tlm::tlm_mm_interface {
  public:
    MemoryManager() = default;
    MemoryManager(const MemoryManager&) = delete;
    MemoryManager& operator=(const MemoryManager&) = delete;
    ~MemoryManager() override;

    // A payload with reference count 0 and this manager as its mm, set up
    // for the stream convention of axis_extension.hpp: TLM_WRITE_COMMAND,
    // address 0, a zeroed data array of data_bytes (data_length and
    // streaming width = data_bytes), no byte enables, no DMI hint,
    // TLM_INCOMPLETE_RESPONSE, and an AxisExtension with tuser 0, tlast true.
    tlm::tlm_generic_payload* allocate(std::size_t data_bytes);

    // Called by tlm_generic_payload::release() when the count reaches 0.
    // Reports an SC_ERROR for a payload of another pool or a double free.
    void free(tlm::tlm_generic_payload* gp) override;

    std::size_t created() const { return all_.size(); }     // pool size
    std::size_t available() const { return free_.size(); }  // idle payloads
    std::size_t in_use() const { return all_.size() - free_.size(); }
    uint64_t allocations() const { return allocations_; }   // allocate() calls

  private:
    struct Pooled final : tlm::tlm_generic_payload {
        explicit Pooled(MemoryManager* mm) : tlm::tlm_generic_payload(mm), owner(mm) {}
        const MemoryManager* owner;  // free() knows its own in O(1)
        std::vector<uint8_t> buffer;
        AxisExtension* axis = nullptr;  // owned by the payload (freed by its destructor)
        bool idle = false;
    };
    std::vector<std::unique_ptr<Pooled>> all_;
    std::vector<Pooled*> free_;
    uint64_t allocations_ = 0;
};

}  // namespace mrca::protocol
