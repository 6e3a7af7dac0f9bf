#include "src/channel/ordered_views.h"

#include <condition_variable>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

namespace terrainfo {

namespace {

// Shared state of ForEachClaimedView: rows rendered out of order wait in `pending`, by claim
// sequence, until every row claimed before them has been consumed.
struct ClaimQueue {
  std::mutex mutex;
  std::condition_variable cv;
  size_t claimed = 0, turn = 0, max_ahead = 0;
  bool exhausted = false, draining = false, stop = false;
  std::map<size_t, std::pair<size_t, std::unique_ptr<ViewHits>>> pending;  // seq → (view, row)
  std::vector<std::unique_ptr<ViewHits>> pool;
  std::exception_ptr error;
};

void ClaimWorker(ClaimQueue& q, const std::vector<Camera>& cameras, const VisibilityEngine& engine,
                 const ClaimView& claim, const std::function<void(size_t, ViewHits&)>& consume,
                 const std::function<void(ViewHits&)>& prepare) {
  try {
    std::unique_ptr<EngineWorker> worker = engine.NewWorker();
    for (;;) {
      std::unique_ptr<ViewHits> row;
      size_t v, seq;
      {
        std::unique_lock<std::mutex> lock(q.mutex);
        q.cv.wait(lock, [&] { return q.stop || q.exhausted || q.claimed < q.turn + q.max_ahead; });
        if (q.stop || q.exhausted) return;
        // Claimed under the queue's lock: the sequence numbers follow the order of the claims.
        const std::optional<size_t> next = claim();
        if (!next || *next >= cameras.size()) {
          q.exhausted = true;
          q.cv.notify_all();
          return;
        }
        v = *next;
        seq = q.claimed++;
        if (!q.pool.empty()) {
          row = std::move(q.pool.back());
          q.pool.pop_back();
        } else {
          row = std::make_unique<ViewHits>();
        }
      }
      worker->Render(cameras[v], *row);
      if (prepare) prepare(*row);
      std::unique_lock<std::mutex> lock(q.mutex);
      q.pending.emplace(seq, std::make_pair(v, std::move(row)));
      if (q.draining) continue;
      q.draining = true;
      for (auto it = q.pending.find(q.turn); it != q.pending.end() && !q.stop;
           it = q.pending.find(q.turn)) {
        const size_t view = it->second.first;
        std::unique_ptr<ViewHits> ready = std::move(it->second.second);
        q.pending.erase(it);
        lock.unlock();
        consume(view, *ready);  // only the draining thread touches turn's row
        lock.lock();
        q.pool.push_back(std::move(ready));
        ++q.turn;
        q.cv.notify_all();
      }
      q.draining = false;
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(q.mutex);
    if (!q.error) q.error = std::current_exception();
    q.stop = true;
    q.draining = false;
    q.cv.notify_all();
  }
}

}  // namespace

void ForEachClaimedView(const std::vector<Camera>& cameras, const VisibilityEngine& engine,
                        int threads, const ClaimView& claim,
                        const std::function<void(size_t, ViewHits&)>& consume,
                        const std::function<void(ViewHits&)>& prepare, size_t rows_ahead) {
  ClaimQueue q;
  q.max_ahead = rows_ahead > 0 ? rows_ahead : 2 * static_cast<size_t>(threads) + 1;
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back([&] { ClaimWorker(q, cameras, engine, claim, consume, prepare); });
  }
  ClaimWorker(q, cameras, engine, claim, consume, prepare);
  for (auto& th : pool) th.join();
  if (q.error) std::rethrow_exception(q.error);
}

void ForEachViewOrdered(const std::vector<Camera>& cameras, const VisibilityEngine& engine,
                        int threads, const std::function<void(size_t, const ViewHits&)>& consume,
                        const std::function<void(ViewHits&)>& prepare, size_t rows_ahead) {
  size_t next = 0;  // only touched by claim, under the queue's lock
  ForEachClaimedView(
      cameras, engine, threads,
      [&]() -> std::optional<size_t> {
        if (next >= cameras.size()) return std::nullopt;
        return next++;
      },
      [&](size_t v, ViewHits& hits) { consume(v, hits); }, prepare, rows_ahead);
}

}  // namespace terrainfo
