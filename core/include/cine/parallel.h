#pragma once
// Deterministic data parallelism. Work is cut into chunks by index alone (never by thread), so a
// caller that writes per-index or per-chunk results and reduces them in chunk order gets the same
// bits at any thread count.
#include <cstddef>
#include <functional>

namespace cine {

// Worker threads used by parallel_for. Default: the CINE_THREADS environment variable if set,
// else the hardware concurrency.
int thread_count();
void set_thread_count(int n);  // n >= 1

// Calls body(begin, end) over [0, n) in chunks of `grain` indices (the last may be shorter),
// spread over the workers; returns when all are done. Chunk c covers [c*grain, min(n,(c+1)*grain)).
void parallel_for(size_t n, size_t grain, const std::function<void(size_t begin, size_t end)>& body);

// Number of chunks parallel_for(n, grain, ...) makes: for per-chunk partial results.
inline size_t chunk_count(size_t n, size_t grain) { return grain == 0 ? 0 : (n + grain - 1) / grain; }

}  // namespace cine
