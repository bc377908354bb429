// Painter's engine, the paper's global visibility algorithm [SK98 §6, fig. 6]:
// patches sorted by centroid depth along d and drawn in that order into one id
// buffer; each pixel is read before it is overwritten, so the id read is the
// line's previous hit and the pair (read, written) exchanges radiance.
// Approximate where centroid order and depth order disagree (see
// visibility_engine.h). Sequential by nature (the order of writes is the
// algorithm); only the projection and the sort run in parallel.

#include "rb/transport/bundle/transfer.h"
#include "rb/transport/bundle/visibility_engine.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <chrono>
#include <utility>

namespace rb {

namespace {

class PainterEngine final : public VisibilityEngine {
public:
    void transfer(const TransferJob& job, PatchIncoming& incoming, PhaseTimes& times) override {
        auto t0 = std::chrono::steady_clock::now();
        const size_t patches = job.geometry.size();
        const int n = job.map.n;
        m_tris.resize(patches);
        m_order.resize(patches);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, patches, kPatchChunk), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                m_tris[i] = projectTriangle(job.map, job.geometry.patches[i].p);
                m_order[i] = {m_tris[i].centroidDepth(), uint32_t(i)};
            }
        }, tbb::simple_partitioner());
        // Keys (depth, id) are unique, so the sorted order does not depend on the sort's scheduling.
        tbb::parallel_sort(m_order.begin(), m_order.end());

        incoming.plus.assign(patches, Rgb());
        incoming.minus.assign(patches, Rgb());
        m_ids.assign(size_t(n) * size_t(n), kNoPatch);
        const PackedRgb* Lplus = job.radiance.plus.data();
        const PackedRgb* Lminus = job.radiance.minus.data();
        Rgb* Iplus = incoming.plus.data();
        Rgb* Iminus = incoming.minus.data();
        uint32_t* ids = m_ids.data();
        const Rgb env = job.environment;
        const bool twoWay = job.twoWay;
        for (const auto& entry : m_order) {
            const uint32_t i = entry.second;  // not a structured binding: clang 15 cannot capture one
            rasterizeTriangle(m_tris[i], n, 0, n, [&](int x, int y, float) {
                uint32_t& slot = ids[size_t(y) * size_t(n) + size_t(x)];
                uint32_t j = slot;  // read ...
                slot = i;           // ... then write
                if (j == kNoPatch) {
                    Iminus[i] += env;
                } else {
                    Iminus[i] += unpack(Lplus[j]);
                    if (twoWay) Iplus[j] += unpack(Lminus[i]);
                }
            });
        }
        // The last patch drawn into a pixel is the line's last hit: it sees the environment along +d.
        if (twoWay) {
            for (size_t p = 0, end = m_ids.size(); p < end; ++p)
                if (ids[p] != kNoPatch) Iplus[ids[p]] += env;
        }
        times.raster += secondsSince(t0);

        auto t1 = std::chrono::steady_clock::now();
        normalizeIncoming(job, incoming);
        times.transfer += secondsSince(t1);
    }

    std::string name() const override { return "painter"; }

    size_t scratchBytes() const override {
        return m_tris.capacity() * sizeof(MapTriangle) + m_order.capacity() * sizeof(m_order[0]) +
               m_ids.capacity() * sizeof(uint32_t);
    }

private:
    std::vector<MapTriangle> m_tris;
    std::vector<std::pair<float, uint32_t>> m_order;
    std::vector<uint32_t> m_ids;
};

}  // namespace

std::unique_ptr<VisibilityEngine> makePainterEngine() { return std::make_unique<PainterEngine>(); }

}  // namespace rb
