// The engine workers on item buffers (rasterizer.h): RasterEngine, NewItemWorker for any source of
// items, the area modes measured on them (pixel counts, supersample tiles, analytic), CountItems
// and TileCamera.
#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "src/channel/rasterizer.h"

namespace terrainfo {

namespace {

class ItemWorker : public EngineWorker {
 public:
  ItemWorker(const Mesh& mesh, const RasterOptions& options, std::unique_ptr<ItemSource> source)
      : rasterizer_(mesh, options),
        area_(options.area),
        source_(std::move(source)),
        counts_(mesh.triangles.size(), 0) {}
  void Render(const Camera& camera, ViewHits& hits) override {
    if (area_.mode == AreaMode::kSupersample) return RenderTiles(camera, hits);
    Items(camera);
    if (area_.mode == AreaMode::kAnalytic) {
      if (source_) {
        // The source's items decide which centres a triangle won; the rasterizer's pass says at
        // how many of its centres it is hidden (covered minus won there). Coverage becomes
        // won + hidden, so a centre on an edge that the two engines give to different neighbours
        // biases neither (won / covered with the rasterizer's coverage would lose it).
        rasterizer_.Cover(camera, buffer_);
        for (uint32_t id : buffer_.own_items) {
          if (id != ItemBuffer::kEmpty) --buffer_.coverage[id];
        }
      }
      for (uint32_t id : buffer_.items) {
        if (id == ItemBuffer::kEmpty) continue;
        const uint32_t before = counts_[id]++;
        if (source_) {
          if (before == 0) buffer_.covering.push_back(id);  // perhaps not covered here
          ++buffer_.coverage[id];
        }
      }
      if (source_) {  // MeasureAnalytic reads the list ascending, each triangle once
        std::vector<uint32_t>& list = buffer_.covering;
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
      }
      rasterizer_.MeasureAnalytic(buffer_, counts_, hits);
      return;
    }
    CountItems(buffer_, counts_, hits);
  }

 private:
  void Items(const Camera& camera) {
    if (source_) {
      source_->RenderItems(camera, buffer_);
    } else {
      rasterizer_.Render(camera, buffer_);
    }
  }

  // supersample:K — pixel counts of the K×K tiles, in tile order, divided by K².
  void RenderTiles(const Camera& camera, ViewHits& hits) {
    hits.Clear();
    const int k = area_.factor;
    for (int ty = 0; ty < k; ++ty) {
      for (int tx = 0; tx < k; ++tx) {
        Items(TileCamera(camera, k, tx, ty));
        for (uint32_t id : buffer_.items) {
          if (id != ItemBuffer::kEmpty && counts_[id]++ == 0) hits.ids.push_back(id);
        }
      }
    }
    const double scale = 1.0 / (static_cast<double>(k) * k);
    hits.unit = scale;
    hits.areas.resize(hits.ids.size());
    for (size_t n = 0; n < hits.ids.size(); ++n) {
      hits.areas[n] = counts_[hits.ids[n]] * scale;
      counts_[hits.ids[n]] = 0;
      hits.total += hits.areas[n];
    }
  }

  Rasterizer rasterizer_;
  AreaSpec area_;
  std::unique_ptr<ItemSource> source_;  // null: the rasterizer draws the items
  ItemBuffer buffer_;
  std::vector<uint32_t> counts_;
};

}  // namespace

void CountItems(const ItemBuffer& buffer, std::vector<uint32_t>& counts, ViewHits& hits) {
  hits.Clear();
  for (uint32_t id : buffer.items) {
    if (id == ItemBuffer::kEmpty) continue;
    if (counts[id]++ == 0) hits.ids.push_back(id);
  }
  hits.areas.resize(hits.ids.size());
  hits.unit = 1.0;
  double total = 0;
  for (size_t k = 0; k < hits.ids.size(); ++k) {
    const uint32_t c = counts[hits.ids[k]];
    counts[hits.ids[k]] = 0;
    hits.areas[k] = c;
    total += c;
  }
  hits.total = total;
}

Camera TileCamera(const Camera& view, int factor, int tx, int ty) {
  Camera tile = view;
  tile.fx = view.fx * factor;
  tile.fy = view.fy * factor;
  tile.cx = view.cx * factor - static_cast<double>(tx) * view.width;
  tile.cy = view.cy * factor - static_cast<double>(ty) * view.height;
  return tile;
}

RasterEngine::RasterEngine(const Mesh& mesh, const RasterOptions& options)
    : mesh_(mesh), options_(options) {
  options_.Check();
}

std::unique_ptr<EngineWorker> RasterEngine::NewWorker() const {
  return NewItemWorker(mesh_, options_, nullptr);
}

std::unique_ptr<EngineWorker> NewItemWorker(const Mesh& mesh, const RasterOptions& options,
                                            std::unique_ptr<ItemSource> source) {
  return std::make_unique<ItemWorker>(mesh, options, std::move(source));
}

}  // namespace terrainfo
