// The --keep-channel gather of the distributed channel (RowGather, channel_mpi.h): the rows of
// pass 1, held by the ranks that rendered them, streamed to rank 0 in view order.
#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>

#include "src/channel/area_code.h"
#include "src/core/error.h"
#include "src/mpi/mpi_common.h"
#include "src/mpi/session.h"

namespace terrainfo::mpi {

namespace {

constexpr size_t kRowHeader = 34;

// A row as bytes, for the --keep-channel gather (RowGatherImpl): view, count, total, unit,
// area-code flag, ids, then the areas — as 16-bit area codes when the row holds code values
// (analytic areas: exact, channel/area_code.h), else as doubles: 6 or 12 bytes per nonzero.
void PackRow(size_t view, const ViewHits& h, std::vector<uint8_t>& out) {
  const uint64_t v = view, n = h.size();
  const bool codes = h.area_codes;
  out.resize(kRowHeader + n * (codes ? 6 : 12));
  uint8_t* p = out.data();
  std::memcpy(p, &v, 8);
  std::memcpy(p + 8, &n, 8);
  std::memcpy(p + 16, &h.total, 8);
  std::memcpy(p + 24, &h.unit, 8);
  p[32] = codes ? 1 : 0;
  p[33] = 0;
  p += kRowHeader;
  if (n == 0) return;
  std::memcpy(p, h.ids.data(), n * 4);
  p += n * 4;
  if (codes) {
    for (size_t k = 0; k < n; ++k) {
      const uint16_t c = AreaToCode(h.areas[k]);
      std::memcpy(p + 2 * k, &c, 2);
    }
  } else {
    std::memcpy(p, h.areas.data(), n * 8);
  }
}

// Returns the row's view.
size_t UnpackRow(const std::vector<uint8_t>& in, ViewHits& h) {
  h.Clear();
  if (in.size() < kRowHeader) throw Error("MPI: a truncated channel row arrived");
  uint64_t v = 0, n = 0;
  std::memcpy(&v, in.data(), 8);
  std::memcpy(&n, in.data() + 8, 8);
  const bool codes = in[32] != 0;
  if (in.size() != kRowHeader + n * (codes ? 6 : 12)) {
    throw Error("MPI: a channel row of the wrong size arrived");
  }
  std::memcpy(&h.total, in.data() + 16, 8);
  std::memcpy(&h.unit, in.data() + 24, 8);
  h.area_codes = codes;
  const uint8_t* p = in.data() + kRowHeader;
  h.ids.resize(n);
  h.areas.resize(n);
  if (n == 0) return static_cast<size_t>(v);
  std::memcpy(h.ids.data(), p, n * 4);
  p += n * 4;
  if (codes) {
    for (size_t k = 0; k < n; ++k) {
      uint16_t c;
      std::memcpy(&c, p + 2 * k, 2);
      h.areas[k] = CodeToArea(c);
    }
  } else {
    std::memcpy(h.areas.data(), p, n * 8);
  }
  return static_cast<size_t>(v);
}

class RowGatherImpl final : public RowGather {
 public:
  RowGatherImpl(const std::vector<Camera>& cameras, const VisibilityEngine& engine,
                std::unique_ptr<SparseChannelStore> store, std::vector<size_t> mine,
                std::vector<int> owner)
      : cameras_(cameras),
        engine_(engine),
        store_(std::move(store)),
        mine_(std::move(mine)),
        owner_(std::move(owner)) {}

  void ForEachRow(const std::function<void(size_t, const ViewHits&)>& consume) override {
    const int rank = Rank();
    ViewHits row;
    std::vector<uint8_t> bytes;
    if (rank != 0) {
      // Own rows in ascending order: rank 0 asks for rows in view order, so the row it waits for
      // is always the next one its owner sends — no deadlock.
      for (size_t k = 0; k < mine_.size(); ++k) {
        LocalRow(k, row);
        PackRow(mine_[k], row, bytes);
        MPI_Send(bytes.data(), ToCount(bytes.size(), "a channel row"), MPI_BYTE, 0, kTagRow,
                 MPI_COMM_WORLD);
      }
      return;
    }
    size_t k = 0;
    for (size_t v = 0; v < owner_.size(); ++v) {
      if (owner_[v] == 0) {
        LocalRow(k++, row);
      } else {
        MPI_Status status;
        MPI_Probe(owner_[v], kTagRow, MPI_COMM_WORLD, &status);
        int count = 0;
        MPI_Get_count(&status, MPI_BYTE, &count);
        bytes.resize(static_cast<size_t>(count));
        MPI_Recv(bytes.data(), count, MPI_BYTE, owner_[v], kTagRow, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        UnpackRow(bytes, row);
      }
      consume(v, row);
    }
  }

 private:
  void LocalRow(size_t k, ViewHits& row) {
    if (!store_->overflowed()) {
      store_->Decode(k, row);
      return;
    }
    if (!worker_) worker_ = engine_.NewWorker();
    worker_->Render(cameras_[mine_[k]], row);
  }

  const std::vector<Camera>& cameras_;
  const VisibilityEngine& engine_;
  std::unique_ptr<SparseChannelStore> store_;
  std::vector<size_t> mine_;  // this rank's views, ascending (= its store's rows)
  std::vector<int> owner_;    // per view, the rank that rendered it
  std::unique_ptr<EngineWorker> worker_;
};

}  // namespace

std::unique_ptr<RowGather> MakeRowGather(const std::vector<Camera>& cameras,
                                         const VisibilityEngine& engine,
                                         std::unique_ptr<SparseChannelStore> store,
                                         std::vector<size_t> mine, std::vector<int> owner) {
  return std::make_unique<RowGatherImpl>(cameras, engine, std::move(store), std::move(mine),
                                         std::move(owner));
}

}  // namespace terrainfo::mpi
