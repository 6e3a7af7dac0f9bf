#pragma once
// Views rendered by worker threads out of order and consumed in order, one at a time: pass 1 of
// the channel in one process (ComputeChannel, views 0, 1, 2, ...) and on each MPI rank (the views
// the rank claims from the job's shared counter, src/mpi/). Consuming in a fixed order is what
// makes the sums bitwise the same for any thread count.
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "src/channel/engine.h"
#include "src/core/camera.h"

namespace terrainfo {

// Hands out the next view to render, or nullopt (or a view beyond the last camera) when none is
// left; it is then not called again. Called under the queue's lock, one call at a time: the order
// of the claims is the order in which the rows are consumed.
using ClaimView = std::function<std::optional<size_t>()>;

// Renders the views that `claim` hands out on `threads` workers and calls consume(v, row) for
// them in the order they were claimed, one call at a time. consume may take the row's contents
// (swap them out); the row's storage then serves a later render. At most `rows_ahead` rows, the
// one due next included, are claimed and not yet consumed (0: 2 per thread + 1); each holds its
// entries. `prepare`, when given, runs on each row in the thread that rendered it, before
// consume. The first exception from a worker, claim or consume stops the claims and is rethrown
// after all workers stopped.
void ForEachClaimedView(const std::vector<Camera>& cameras, const VisibilityEngine& engine,
                        int threads, const ClaimView& claim,
                        const std::function<void(size_t, ViewHits&)>& consume,
                        const std::function<void(ViewHits&)>& prepare = {}, size_t rows_ahead = 0);

// ForEachClaimedView over views [0, n) in view order: consume(v, hits) for v = 0, 1, 2, ...
void ForEachViewOrdered(const std::vector<Camera>& cameras, const VisibilityEngine& engine,
                        int threads, const std::function<void(size_t, const ViewHits&)>& consume,
                        const std::function<void(ViewHits&)>& prepare = {}, size_t rows_ahead = 0);

}  // namespace terrainfo
