// The one worker pool of the sweeps: trials, strategy collections and transfer pairs.
#pragma once

#include <cstddef>
#include <functional>

namespace pushbench {

/// Runs `job(i)` once for every i in [0, n), on at most `threads` workers (the calling thread is
/// one of them), taking the next i as each finishes. The first job that throws stops the others
/// from taking more; once all have stopped, its exception is rethrown. Results belong in slots
/// indexed by i, so they do not depend on the number of threads.
void parallel_for(size_t n, int threads, const std::function<void(size_t)>& job);

/// `requested` workers, or one per core when 0 (at least one).
int worker_count(int requested);

}  // namespace pushbench
