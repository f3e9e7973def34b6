// The engine's one way of spreading CPU work over cores: the walk, VPL placement, the path
// tracer, clamp compensation and the visibility oracle all run through these. Work is handed
// out in chunks taken in order from a shared counter, so every result that is written per item
// is the same for any thread count; worker 0 is the calling thread, which is the one that may
// report progress.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

namespace irad {

// `asked` threads, or every core the machine has when asked is 0.
unsigned threadCount(unsigned asked);

// Runs worker(w) for w = 0 .. threads - 1, w = 0 on the calling thread, and returns when all
// have returned.
void runOnThreads(unsigned threads, const std::function<void(unsigned worker)>& worker);

// [0, n) handed out in chunks of `chunk` items, in order, to whichever thread asks next.
class ChunkQueue {
public:
    ChunkQueue(uint64_t n, uint64_t chunk) : n_(n), chunk_(chunk ? chunk : 1) {}
    // The next chunk [begin, end); false once every chunk has been taken.
    bool take(uint64_t& begin, uint64_t& end) {
        begin = next_.fetch_add(chunk_, std::memory_order_relaxed);
        if (begin >= n_) return false;
        end = begin + chunk_ < n_ ? begin + chunk_ : n_;
        return true;
    }

private:
    std::atomic<uint64_t> next_{0};
    const uint64_t n_, chunk_;
};

// fn(i) for every i < n on `threads` threads, in chunks of `chunk`; fn must write only what
// belongs to item i.
void parallelFor(uint64_t n, uint64_t chunk, unsigned threads, const std::function<void(uint64_t i)>& fn);

}  // namespace irad
