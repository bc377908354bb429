#include "rb/transport/bundle/transfer.h"

#include "rb/core/check.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace rb {

void gatherIncoming(const TransferJob& job, std::span<const LineFragment> frags, std::span<const size_t> chunkBegin,
                    bool firstStretch, bool lastStretch, PatchIncoming& incoming) {
    const size_t n = job.geometry.size();
    const size_t chunks = job.geometry.chunks();
    RB_CHECK(chunkBegin.size() == chunks + 1);
    if (firstStretch) {
        incoming.plus.resize(n);
        incoming.minus.resize(n);
    }
    RB_CHECK(incoming.plus.size() == n && incoming.minus.size() == n);
    const PackedRgb* Lplus = job.radiance.plus.data();
    const PackedRgb* Lminus = job.radiance.minus.data();
    const float scale = float(job.map.pixelArea());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t c = r.begin(); c != r.end(); ++c) {
            const size_t lo = job.geometry.chunkStart[c], hi = job.geometry.chunkStart[c + 1];
            Rgb* Iplus = incoming.plus.data();
            Rgb* Iminus = incoming.minus.data();
            if (firstStretch) {
                std::fill(Iplus + lo, Iplus + hi, Rgb());
                std::fill(Iminus + lo, Iminus + hi, Rgb());
            }
            for (const LineFragment& f : frags.subspan(chunkBegin[c], chunkBegin[c + 1] - chunkBegin[c])) {
                // Light going along +d arrives from the predecessor: ωi = -d.
                Iminus[f.patch] += f.pred == kNoPatch ? job.environment : unpack(Lplus[f.pred]);
                // Light going along -d arrives from the successor: ωi = +d.
                if (job.twoWay) Iplus[f.patch] += f.succ == kNoPatch ? job.environment : unpack(Lminus[f.succ]);
            }
            if (lastStretch) {
                for (size_t i = lo; i < hi; ++i) {
                    const float w = scale * job.geometry.invArea[i];
                    Iplus[i] *= w;
                    Iminus[i] *= w;
                }
            }
        }
    }, tbb::simple_partitioner());
}

void normalizeIncoming(const TransferJob& job, PatchIncoming& incoming) {
    const size_t n = job.geometry.size();
    const float scale = float(job.map.pixelArea());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kPatchChunk), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            float w = scale * job.geometry.invArea[i];
            incoming.plus[i] *= w;
            incoming.minus[i] *= w;
        }
    }, tbb::simple_partitioner());
}

}  // namespace rb
