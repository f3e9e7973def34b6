#include "util/parallel.h"

#include <algorithm>
#include <thread>
#include <vector>

namespace irad {

unsigned threadCount(unsigned asked) { return asked ? asked : std::max(1u, std::thread::hardware_concurrency()); }

void runOnThreads(unsigned threads, const std::function<void(unsigned worker)>& worker) {
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker, t);
    worker(0);
    for (std::thread& t : pool) t.join();
}

void parallelFor(uint64_t n, uint64_t chunk, unsigned threads, const std::function<void(uint64_t i)>& fn) {
    ChunkQueue queue(n, chunk);
    runOnThreads(threads, [&](unsigned) {
        for (uint64_t begin, end; queue.take(begin, end);)
            for (uint64_t i = begin; i < end; ++i) fn(i);
    });
}

}  // namespace irad
