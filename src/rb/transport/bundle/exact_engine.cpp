// Exact engine: every global line's hits sorted by their true depth along d
// (SK98 §5). Parallel and deterministic:
//   1. per patch chunk, rasterize into one fragment list, then group it by
//      raster band (counting sort, stable: patch order within each band);
//   2. per band, bucket the band's fragments by pixel (counting sort) and sort
//      each pixel's list by (depth, patch id) — the tie on id makes the order,
//      and so the result, independent of scheduling; then tell each fragment
//      its neighbours on the line;
//   3. per chunk, gather L of the neighbours into I (transfer.cpp).

#include "rb/transport/bundle/transfer.h"
#include "rb/transport/bundle/visibility_engine.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <span>

namespace rb {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class ExactEngine final : public VisibilityEngine, public LineIndex {
public:
    void transfer(const TransferJob& job, PatchIncoming& incoming, PhaseTimes& times) override {
        auto t0 = std::chrono::steady_clock::now();
        const int n = job.map.n;
        m_n = n;
        const int bands = (n + kBandRows - 1) / kBandRows;
        const size_t patches = job.geometry.size();
        const size_t chunks = (patches + kPatchChunk - 1) / kPatchChunk;
        m_chunks.resize(chunks);
        m_bands.resize(size_t(bands));
        rasterize(job, bands, chunks);
        orderLines(n, bands, chunks);
        times.raster += secondsSince(t0);

        auto t1 = std::chrono::steady_clock::now();
        gatherIncoming(job, m_fragments, incoming);
        times.transfer += secondsSince(t1);
    }

    std::string name() const override { return "exact"; }

    size_t scratchBytes() const override {
        size_t bytes = 0;
        for (const auto& c : m_chunks)
            bytes += (c.raw.capacity() + c.byBand.capacity()) * sizeof(LineFragment) +
                     c.bandStart.capacity() * sizeof(uint32_t);
        for (const auto& b : m_bands)
            bytes += b.start.capacity() * sizeof(uint32_t) + b.entries.capacity() * sizeof(Entry);
        return bytes;
    }

    const LineIndex* lines() const override { return this; }

    std::span<const LineHit> line(int x, int y) const override {
        const Band& band = m_bands[size_t(y / kBandRows)];
        const size_t p = size_t(y % kBandRows) * size_t(m_n) + size_t(x);
        // After orderBand, start[p] is the end of pixel p's list (see the scatter).
        const uint32_t begin = p == 0 ? 0 : band.start[p - 1], end = band.start[p];
        return std::span<const LineHit>(band.entries.data() + begin, end - begin);
    }

private:
    using Entry = LineHit;
    struct Band {
        std::vector<uint32_t> start;  // per pixel of the band, +1; counting sort
        std::vector<Entry> entries;
    };

    void rasterize(const TransferJob& job, int bands, size_t chunks) {
        const size_t patches = job.geometry.size();
        const int n = job.map.n;
        m_fragments.resize(chunks);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t c = r.begin(); c != r.end(); ++c) {
                Chunk& chunk = m_chunks[c];
                chunk.raw.clear();
                chunk.bandStart.assign(size_t(bands) + 1, 0);
                size_t hi = std::min(patches, (c + 1) * kPatchChunk);
                for (size_t i = c * kPatchChunk; i < hi; ++i) {
                    MapTriangle tri = projectTriangle(job.map, job.geometry.patches[i].p);
                    uint32_t id = uint32_t(i);
                    rasterizeTriangle(tri, n, 0, n, [&](int x, int y, float depth) {
                        chunk.raw.push_back({uint32_t(y) * uint32_t(n) + uint32_t(x), depth, id});
                        ++chunk.bandStart[size_t(y / kBandRows) + 1];
                    });
                }
                // Group by band, keeping patch order inside each band.
                for (int b = 0; b < bands; ++b) chunk.bandStart[size_t(b) + 1] += chunk.bandStart[size_t(b)];
                chunk.byBand.resize(chunk.raw.size());
                chunk.cursor.assign(chunk.bandStart.begin(), chunk.bandStart.end() - 1);
                const uint32_t rowPixels = uint32_t(kBandRows) * uint32_t(n);
                for (const LineFragment& f : chunk.raw) chunk.byBand[chunk.cursor[f.pixel / rowPixels]++] = f;
                m_fragments[c] = std::span<LineFragment>(chunk.byBand);
            }
        }, tbb::simple_partitioner());
    }

    void orderLines(int n, int bands, size_t chunks) {
        tbb::parallel_for(tbb::blocked_range<int>(0, bands, 1), [&](const tbb::blocked_range<int>& r) {
            for (int b = r.begin(); b != r.end(); ++b) orderBand(n, chunks, b);
        }, tbb::simple_partitioner());
    }

    std::span<LineFragment> bandOf(size_t c, int b) {
        Chunk& chunk = m_chunks[c];
        return std::span<LineFragment>(chunk.byBand).subspan(chunk.bandStart[size_t(b)],
                                                             chunk.bandStart[size_t(b) + 1] - chunk.bandStart[size_t(b)]);
    }

    void orderBand(int n, size_t chunks, int b) {
        Band& band = m_bands[size_t(b)];
        const uint32_t base = uint32_t(b * kBandRows) * uint32_t(n);
        const uint32_t pixels = uint32_t(std::min(kBandRows, n - b * kBandRows)) * uint32_t(n);
        band.start.assign(size_t(pixels) + 1, 0);
        size_t total = 0;
        for (size_t c = 0; c < chunks; ++c) {
            std::span<const LineFragment> frags = bandOf(c, b);
            total += frags.size();
            for (const LineFragment& f : frags) ++band.start[f.pixel - base + 1];
        }
        for (uint32_t p = 0; p < pixels; ++p) band.start[p + 1] += band.start[p];
        band.entries.resize(total);
        // Scatter: start[p] advances to the end of pixel p's range = start of p+1.
        for (size_t c = 0; c < chunks; ++c) {
            for (LineFragment& f : bandOf(c, b)) band.entries[band.start[f.pixel - base]++] = {f.depth, f.patch, &f};
        }
        uint32_t begin = 0;
        for (uint32_t p = 0; p < pixels; ++p) {
            uint32_t end = band.start[p];
            Entry* list = band.entries.data() + begin;
            const uint32_t m = end - begin;
            // Lists are short (a few hits per line): insertion sort by (depth, id).
            for (uint32_t k = 1; k < m; ++k) {
                Entry e = list[k];
                uint32_t j = k;
                while (j > 0 && (list[j - 1].depth > e.depth ||
                                 (list[j - 1].depth == e.depth && list[j - 1].patch > e.patch))) {
                    list[j] = list[j - 1];
                    --j;
                }
                list[j] = e;
            }
            for (uint32_t k = 0; k < m; ++k) {
                list[k].fragment->pred = k > 0 ? list[k - 1].patch : kNoPatch;
                list[k].fragment->succ = k + 1 < m ? list[k + 1].patch : kNoPatch;
            }
            begin = end;
        }
    }

    struct Chunk {
        std::vector<LineFragment> raw;     // raster order
        std::vector<LineFragment> byBand;  // grouped by band, patch order within a band
        std::vector<uint32_t> bandStart;   // bands + 1 offsets into byBand
        std::vector<uint32_t> cursor;
    };
    std::vector<Chunk> m_chunks;
    std::vector<std::span<LineFragment>> m_fragments;  // byBand of each chunk, for the gather
    std::vector<Band> m_bands;
    int m_n = 0;
};

}  // namespace

std::unique_ptr<VisibilityEngine> makeExactEngine() { return std::make_unique<ExactEngine>(); }

}  // namespace rb
