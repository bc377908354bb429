// Exact engine: every global line's hits sorted by their true depth along d
// (SK98 §5). Parallel, deterministic, and bounded: a line keeps one fragment
// per patch it crosses, so the fragments grow with the depth complexity times
// the map's area; a map whose fragments do not fit the scratch budget is
// processed in stretches that do, and the memory stays fixed whatever the
// overlap.
//   0. At once, where the map fits with a raster-order copy of its fragments
//      (ordinary scenes): per patch chunk, rasterize into a list, counting the
//      fragments of every band of rows, then copy the lists into place in one
//      array: chunk-major, then by band, patch order within a band.
//      Otherwise: count the fragments of every chunk and row (rasterizing
//      without storing) and cut the map into stretches of consecutive rows
//      that fit; a row that alone does not fit is cut into spans of pixels
//      (one line is never cut); per stretch, rasterize clipped to it, each
//      fragment straight into place (by row, or by pixel).
// Then per stretch (the whole map at once):
//   1. per block of rows, bucket the fragments by pixel (counting sort) and
//      sort each pixel's list by (depth, patch id) — the tie on id makes the
//      order, and so the result, independent of scheduling; then tell each
//      fragment its neighbours on the line;
//   2. show the lines to the job's visitor (the eye's gather), then gather L
//      of the neighbours into I (transfer.cpp).
// The result is the same to the bit whatever the stretches: the rasterizer's
// depths do not depend on the clip, a line's sorted order is unique, and
// every I_i adds its fragments in raster order across the stretches.

#include "rb/core/check.h"
#include "rb/transport/bundle/transfer.h"
#include "rb/transport/bundle/visibility_engine.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <memory>
#include <span>
#include <type_traits>
#include <utility>

namespace rb {

namespace {

bool hitBefore(const LineHit& a, const LineHit& b) {
    return a.depth < b.depth || (a.depth == b.depth && a.patch < b.patch);
}

/// Sorts a line by (depth, patch id). Lines are short (a few hits), or deep
/// and nearly in order (coincident patches come in id order, already
/// sorted): insertion sort, O(hits + moves). It gives up to std::sort once
/// the moves pass a few per hit, so that a deep line of patches in random
/// order does not cost its length squared. The keys are unique, so every
/// way gives the same order.
void sortLine(LineHit* list, uint32_t m) {
    const uint64_t maxMoves = 8 * uint64_t(m) + 64;
    uint64_t moves = 0;
    for (uint32_t k = 1; k < m; ++k) {
        LineHit e = list[k];
        uint32_t j = k;
        while (j > 0 && hitBefore(e, list[j - 1])) {
            list[j] = list[j - 1];
            --j;
            if (++moves > maxMoves) {
                list[j] = e;
                std::sort(list, list + m, hitBefore);
                return;
            }
        }
        list[j] = e;
    }
}

/// Leaves new elements of trivial types uninitialized: the engine writes
/// every fragment, entry and end before reading it, and a fill of the
/// buffers would be one more serial pass over them.
template <class T>
struct NoFill : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = NoFill<U>;
    };
    template <class U>
    void construct(U* p) noexcept {
        static_assert(std::is_trivially_default_constructible_v<U>);
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};
template <class T>
using Buffer = std::vector<T, NoFill<T>>;

/// A stretch of the map, cut into cells (bands of rows, rows, or pixels of
/// one row), whose fragment counts per chunk a table holds.
struct Stretch {
    size_t begin, end;    ///< lattice-point indices y·N + x
    int row0, row1;       ///< rows [row0, row1) that it touches
    int cellRows;         ///< rows per cell from row0; 0: cells are pixels [cell0, cell0 + cells) of row0
    int cell0, cells;
    std::vector<uint32_t>* table;          ///< counts per chunk (`stride` apart), cells from cell0
    const std::vector<uint64_t>* totals;   ///< count per cell over the chunks
    size_t stride;                         ///< the table's entries per chunk
};

class ExactEngine final : public VisibilityEngine, public LineIndex {
public:
    explicit ExactEngine(size_t mapBytes)
        : m_budget(std::clamp<size_t>(mapBytes / kExactBytesPerFragment, 1, size_t(1) << 31)),
          m_budgetAtOnce(std::min(mapBytes / kExactBytesPerFragmentAtOnce, m_budget)) {}

    void transfer(const TransferJob& job, PatchIncoming& incoming, PhaseTimes& times) override {
        auto t0 = std::chrono::steady_clock::now();
        const int n = job.map.n;
        m_n = n;
        const size_t patches = job.geometry.size();
        m_chunks = job.geometry.chunks();
        RB_CHECK(!job.geometry.chunkStart.empty() && job.geometry.chunkStart.back() == patches);
        m_stretches = 0;
        m_gatherSeconds = m_visitSeconds = 0;
        // At once when the last map fitted: an attempt that does not fit
        // costs up to its budget of rasterizing.
        if (m_lastTotal <= m_budgetAtOnce && rasterizeAtOnce(job, incoming)) {
            finishTransfer(times, t0);
            return;
        }
        countRows(job);
        for (int y = 0; y < n;) {
            if (m_rowTotal[size_t(y)] > m_budget) {
                splitRow(job, y, incoming);
                ++y;
                continue;
            }
            uint64_t total = m_rowTotal[size_t(y)];
            int y1 = y + 1;
            while (y1 < n && total + m_rowTotal[size_t(y1)] <= m_budget) total += m_rowTotal[size_t(y1++)];
            process(job,
                    {size_t(y) * size_t(n), size_t(y1) * size_t(n), y, y1, 1, y, y1 - y, &m_rowCount, &m_rowTotal,
                     size_t(n)},
                    incoming);
            y = y1;
        }
        finishTransfer(times, t0);
    }

    std::string name() const override { return "exact"; }

    size_t scratchBytes() const override {
        return m_fragments.capacity() * sizeof(LineFragment) + m_entries.capacity() * sizeof(LineHit) +
               (m_ends.capacity() + m_rowCount.capacity() + m_pixelCount.capacity()) *
                   sizeof(uint32_t) +
               (m_rowTotal.capacity() + m_pixelTotal.capacity() + m_cellBase.capacity()) * sizeof(uint64_t) +
               m_chunkBegin.capacity() * sizeof(size_t) + rawBytes() +
               (m_patchRows.capacity() + m_chunkRows.capacity()) * sizeof(RowRange);
    }

    size_t rawBytes() const {
        size_t bytes = m_raw.capacity() * sizeof(m_raw[0]);
        for (const auto& raw : m_raw) bytes += raw.capacity() * sizeof(LineFragment);
        return bytes;
    }

    bool ordersLines() const override { return true; }
    int stretches() const override { return m_stretches; }

    std::span<const LineHit> line(int x, int y) const override {
        const size_t q = size_t(y) * size_t(m_n) + size_t(x) - m_begin;
        // After orderCells, m_ends[q] is the end of lattice point q's list.
        const uint32_t begin = q == 0 ? 0 : m_ends[q - 1], end = m_ends[q];
        return std::span<const LineHit>(m_entries.data() + begin, end - begin);
    }

private:
    struct RowRange {
        int lo = INT_MAX, hi = -1;  ///< first and last row with a fragment
        bool meets(int row0, int row1) const { return lo < row1 && hi >= row0; }
    };

    void finishTransfer(PhaseTimes& times, std::chrono::steady_clock::time_point t0) const {
        times.transfer += m_gatherSeconds;
        times.raster += secondsSince(t0) - m_gatherSeconds - m_visitSeconds;
    }

    /// The whole map as one stretch, in one rasterization, where its
    /// fragments fit the budget with a raster-order copy of them
    /// (m_budgetAtOnce): each chunk rasterizes into its own list, counting its
    /// bands of rows, and the lists are then copied into place. False, with nothing
    /// transferred, as soon as the fragments may pass that budget (whether a
    /// map near it is taken at once may depend on the threads' timing; the
    /// result does not).
    bool rasterizeAtOnce(const TransferJob& job, PatchIncoming& incoming) {
        const size_t n = size_t(m_n);
        // The lists and the buffers of m_budgetAtOnce fragments fit the
        // budget together; buffers left from larger stretches go first.
        if (m_fragments.capacity() > m_budgetAtOnce || m_entries.capacity() > m_budgetAtOnce) {
            Buffer<LineFragment>().swap(m_fragments);
            Buffer<LineHit>().swap(m_entries);
        }
        m_raw.resize(m_chunks);
        // Cells of a band of rows (the blocks the lines are ordered in): the
        // copy writes to few places at a time.
        const size_t bands = (n + kBandRows - 1) / kBandRows;
        m_rowCount.assign(m_chunks * bands, 0);
        std::atomic<size_t> total{0};
        std::atomic<bool> over{false};
        tbb::parallel_for(tbb::blocked_range<size_t>(0, m_chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
            MapTriangle tris[kPatchChunk];
            bool inBox[kPatchChunk];  // whether its box holds a lattice point (most do not, on a fine mesh)
            for (size_t c = r.begin(); c != r.end(); ++c) {
                // Room for the chunk's bounding boxes first, so that the lists
                // never pass the budget; then what they took.
                const size_t first = job.geometry.chunkStart[c], count = job.geometry.chunkStart[c + 1] - first;
                size_t bound = 0;
                for (size_t k = 0; k < count; ++k) {
                    tris[k] = projectTriangle(job.map, job.geometry.patches[first + k].p);
                    const size_t points = size_t(latticeBox(tris[k], m_n).count());
                    inBox[k] = points > 0;
                    bound += points;
                }
                if (over.load(std::memory_order_relaxed) ||
                    total.fetch_add(bound, std::memory_order_relaxed) + bound > m_budgetAtOnce) {
                    over.store(true, std::memory_order_relaxed);
                    return;
                }
                std::vector<LineFragment>& raw = m_raw[c];
                raw.clear();
                uint32_t* band = m_rowCount.data() + c * bands;
                for (size_t k = 0; k < count; ++k) {
                    if (!inBox[k]) continue;
                    const uint32_t id = uint32_t(first + k);
                    rasterizeTriangle(tris[k], m_n, 0, m_n, [&](int x, int y, float depth) {
                        raw.push_back({uint32_t(y) * uint32_t(n) + uint32_t(x), depth, id});
                        ++band[y / kBandRows];
                    });
                }
                total.fetch_sub(bound - raw.size(), std::memory_order_relaxed);
            }
        }, tbb::simple_partitioner());
        m_lastTotal = total.load();
        if (over.load()) {
            std::vector<std::vector<LineFragment>>().swap(m_raw);  // the stretches take the memory
            return false;
        }
        m_rowTotal.assign(bands, 0);
        for (size_t c = 0; c < m_chunks; ++c)
            for (size_t b = 0; b < bands; ++b) m_rowTotal[b] += m_rowCount[c * bands + b];
        const Stretch s{0, n * n, 0, m_n, kBandRows, 0, int(bands), &m_rowCount, &m_rowTotal, bands};
        layOut(s, m_budgetAtOnce);
        const size_t bandPixels = size_t(kBandRows) * n;
        tbb::parallel_for(tbb::blocked_range<size_t>(0, m_chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
            std::vector<uint32_t> cursor;
            for (size_t c = r.begin(); c != r.end(); ++c) {
                const uint32_t* start = m_rowCount.data() + c * bands;
                cursor.assign(start, start + bands);
                for (const LineFragment& f : m_raw[c]) m_fragments[cursor[f.pixel / bandPixels]++] = f;
            }
        }, tbb::simple_partitioner());
        orderVisitGather(job, s, incoming);
        // The lists keep their capacity from map to map, and their sizes shift
        // between chunks with d: past the budget together, they start again.
        if (rawBytes() > 2 * m_budgetAtOnce * sizeof(LineFragment))
            std::vector<std::vector<LineFragment>>().swap(m_raw);
        return true;
    }

    /// Step 0: the fragments per chunk and row, and the rows each patch covers.
    void countRows(const TransferJob& job) {
        const size_t patches = job.geometry.size(), n = size_t(m_n);
        m_rowCount.assign(m_chunks * n, 0);
        m_patchRows.resize(patches);
        m_chunkRows.resize(m_chunks);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, m_chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t c = r.begin(); c != r.end(); ++c) {
                uint32_t* count = m_rowCount.data() + c * n;
                RowRange chunkRows;
                for (size_t i = job.geometry.chunkStart[c], hi = job.geometry.chunkStart[c + 1]; i < hi; ++i) {
                    RowRange rows;
                    rasterizeTriangle(projectTriangle(job.map, job.geometry.patches[i].p), m_n, 0, m_n,
                                      [&](int, int y, float) {
                                          ++count[y];
                                          rows.lo = std::min(rows.lo, y);
                                          rows.hi = y;
                                      });
                    m_patchRows[i] = rows;
                    chunkRows.lo = std::min(chunkRows.lo, rows.lo);
                    chunkRows.hi = std::max(chunkRows.hi, rows.hi);
                }
                m_chunkRows[c] = chunkRows;
            }
        }, tbb::simple_partitioner());
        m_rowTotal.assign(n, 0);
        for (size_t c = 0; c < m_chunks; ++c)
            for (size_t y = 0; y < n; ++y) m_rowTotal[y] += m_rowCount[c * n + y];
        m_lastTotal = 0;
        for (uint64_t t : m_rowTotal) m_lastTotal += t;
    }

    /// A row with more fragments than the budget: per chunk and pixel counts
    /// of the row, then spans of pixels that fit.
    void splitRow(const TransferJob& job, int y, PatchIncoming& incoming) {
        const size_t n = size_t(m_n);
        m_pixelCount.assign(m_chunks * n, 0);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, m_chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t c = r.begin(); c != r.end(); ++c) {
                if (!m_chunkRows[c].meets(y, y + 1)) continue;
                uint32_t* count = m_pixelCount.data() + c * n;
                eachPatchIn(job, c, y, y + 1, [&](const MapTriangle& tri, uint32_t) {
                    rasterizeTriangle(tri, m_n, y, y + 1, [&](int x, int, float) { ++count[x]; });
                });
            }
        }, tbb::simple_partitioner());
        m_pixelTotal.assign(n, 0);
        for (size_t c = 0; c < m_chunks; ++c)
            for (size_t x = 0; x < n; ++x) m_pixelTotal[x] += m_pixelCount[c * n + x];
        const size_t row = size_t(y) * n;
        for (int x = 0; x < m_n;) {
            uint64_t total = m_pixelTotal[size_t(x)];
            int x1 = x + 1;
            while (x1 < m_n && total + m_pixelTotal[size_t(x1)] <= m_budget) total += m_pixelTotal[size_t(x1++)];
            process(job,
                    {row + size_t(x), row + size_t(x1), y, y + 1, 0, x, x1 - x, &m_pixelCount, &m_pixelTotal, n},
                    incoming);
            x = x1;
        }
    }

    /// Calls f(triangle, id) for the patches of chunk c with fragments in rows [row0, row1).
    template <class F>
    void eachPatchIn(const TransferJob& job, size_t c, int row0, int row1, F&& f) const {
        for (size_t i = job.geometry.chunkStart[c], hi = job.geometry.chunkStart[c + 1]; i < hi; ++i)
            if (m_patchRows[i].meets(row0, row1)) f(projectTriangle(job.map, job.geometry.patches[i].p), uint32_t(i));
    }

    /// Steps 1–3 for one stretch.
    void process(const TransferJob& job, const Stretch& s, PatchIncoming& incoming) {
        layOut(s, m_budget);
        rasterize(job, s);
        orderVisitGather(job, s, incoming);
    }

    /// Where each chunk's fragments of the stretch go: the table's counts
    /// become starts; the buffers take the stretch's size, with room to grow
    /// up to `most` fragments.
    void layOut(const Stretch& s, size_t most) {
        ++m_stretches;
        m_chunkBegin.resize(m_chunks + 1);
        size_t run = 0;
        for (size_t c = 0; c < m_chunks; ++c) {
            m_chunkBegin[c] = run;
            uint32_t* cell = s.table->data() + c * s.stride + size_t(s.cell0);
            for (int k = 0; k < s.cells; ++k) {
                const uint32_t count = cell[k];
                cell[k] = uint32_t(run);
                run += count;
            }
        }
        m_chunkBegin[m_chunks] = run;
        m_cellBase.resize(size_t(s.cells) + 1);
        m_cellBase[0] = 0;
        for (int k = 0; k < s.cells; ++k)
            m_cellBase[size_t(k) + 1] = m_cellBase[size_t(k)] + (*s.totals)[size_t(s.cell0 + k)];
        RB_CHECK(m_cellBase[size_t(s.cells)] == run);
        fit(m_fragments, run, most);
        fit(m_entries, run, most);
        fit(m_ends, s.end - s.begin, s.end - s.begin);
    }

    void orderVisitGather(const TransferJob& job, const Stretch& s, PatchIncoming& incoming) {
        orderCells(s);

        m_begin = s.begin;
        if (job.lineVisitor) {
            auto t0 = std::chrono::steady_clock::now();
            job.lineVisitor->visit(*this, s.begin, s.end);
            m_visitSeconds += secondsSince(t0);
        }
        auto t1 = std::chrono::steady_clock::now();
        const size_t lines = size_t(m_n) * size_t(m_n);
        gatherIncoming(job, m_fragments, m_chunkBegin, s.begin == 0, s.end == lines, incoming);
        m_gatherSeconds += secondsSince(t1);
    }

    /// Resizes to `size`. A larger one takes a quarter more room, so that
    /// the maps of the next directions seldom allocate again, but never more
    /// than `most` (the budget bounds the capacity, not twice it).
    template <class T>
    static void fit(Buffer<T>& v, size_t size, size_t most) {
        if (v.capacity() < size) {
            Buffer<T>().swap(v);
            v.reserve(std::max(size, std::min(most, size + size / 4)));
        }
        v.resize(size);
    }

    /// Step 1: every fragment of the stretch into its place.
    void rasterize(const TransferJob& job, const Stretch& s) {
        const size_t n = size_t(m_n);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, m_chunks, 1), [&](const tbb::blocked_range<size_t>& r) {
            std::vector<uint32_t> cursor;
            for (size_t c = r.begin(); c != r.end(); ++c) {
                if (m_chunkBegin[c] == m_chunkBegin[c + 1]) continue;
                const uint32_t* start = s.table->data() + c * s.stride + size_t(s.cell0);
                cursor.assign(start, start + s.cells);
                RB_CHECK(s.cellRows <= 1);
                const bool rowCells = s.cellRows == 1;
                const int base = rowCells ? s.row0 : s.cell0;
                eachPatchIn(job, c, s.row0, s.row1, [&](const MapTriangle& tri, uint32_t id) {
                    rasterizeTriangle(tri, m_n, s.row0, s.row1, [&](int x, int y, float depth) {
                        const size_t pixel = size_t(y) * n + size_t(x);
                        if (pixel < s.begin || pixel >= s.end) return;
                        m_fragments[cursor[size_t((rowCells ? y : x) - base)]++] = {uint32_t(pixel), depth, id};
                    });
                });
                // Every cell filled up to the next one's start: the counts held.
                for (int k = 0; k < s.cells; ++k)
                    RB_CHECK(cursor[size_t(k)] == (k + 1 < s.cells ? start[k + 1] : m_chunkBegin[c + 1]));
            }
        }, tbb::simple_partitioner());
    }

    /// Step 2, per block of cells.
    void orderCells(const Stretch& s) {
        // Blocks of a band of rows, or of kBandRows pixels of a deep row.
        const int per = s.cellRows > 0 ? std::max(1, kBandRows / s.cellRows) : kBandRows;
        const int blocks = (s.cells + per - 1) / per;
        tbb::parallel_for(tbb::blocked_range<int>(0, blocks, 1), [&](const tbb::blocked_range<int>& r) {
            for (int b = r.begin(); b != r.end(); ++b) orderBlock(s, b * per, std::min(s.cells, (b + 1) * per));
        }, tbb::simple_partitioner());
    }

    void orderBlock(const Stretch& s, int k0, int k1) {
        const size_t n = size_t(m_n);
        const size_t cellPixels = s.cellRows > 0 ? size_t(s.cellRows) * n : 1;
        const size_t q0 = size_t(k0) * cellPixels, q1 = std::min(size_t(k1) * cellPixels, s.end - s.begin);
        const auto fragments = [&](size_t c) {
            const uint32_t* start = s.table->data() + c * s.stride + size_t(s.cell0);
            const size_t b = start[k0], e = k1 < s.cells ? start[k1] : m_chunkBegin[c + 1];
            return std::span<LineFragment>(m_fragments).subspan(b, e - b);
        };
        uint32_t* ends = m_ends.data();
        std::fill(ends + q0, ends + q1, 0u);
        for (size_t c = 0; c < m_chunks; ++c)
            for (const LineFragment& f : fragments(c)) ++ends[f.pixel - s.begin];
        uint32_t run = uint32_t(m_cellBase[size_t(k0)]);
        for (size_t q = q0; q < q1; ++q) {
            const uint32_t count = ends[q];
            ends[q] = run;
            run += count;
        }
        // Scatter: ends[q] advances from the start of q's list to its end.
        for (size_t c = 0; c < m_chunks; ++c)
            for (LineFragment& f : fragments(c)) m_entries[ends[f.pixel - s.begin]++] = {f.depth, f.patch, &f};
        uint32_t begin = uint32_t(m_cellBase[size_t(k0)]);
        for (size_t q = q0; q < q1; ++q) {
            const uint32_t end = ends[q];
            LineHit* list = m_entries.data() + begin;
            const uint32_t m = end - begin;
            sortLine(list, m);
            for (uint32_t k = 0; k < m; ++k) {
                list[k].fragment->pred = k > 0 ? list[k - 1].patch : kNoPatch;
                list[k].fragment->succ = k + 1 < m ? list[k + 1].patch : kNoPatch;
            }
            begin = end;
        }
    }

    const size_t m_budget;        ///< fragments of one stretch
    const size_t m_budgetAtOnce;  ///< fragments of the map at once (with their raster-order copy)
    uint64_t m_lastTotal = 0;     ///< fragments of the last map (so far, where it did not fit at once)
    std::vector<std::vector<LineFragment>> m_raw;  ///< per chunk, at once: raster order
    int m_n = 0;
    size_t m_chunks = 0;
    std::vector<uint32_t> m_rowCount;    ///< per chunk and row (band, at once): fragments, then (per stretch) starts
    std::vector<uint64_t> m_rowTotal;    ///< per row (band)
    std::vector<uint32_t> m_pixelCount;  ///< the same per pixel of a row cut into spans
    std::vector<uint64_t> m_pixelTotal;
    std::vector<RowRange> m_patchRows, m_chunkRows;
    std::vector<size_t> m_chunkBegin;    ///< the stretch's fragments of chunk c start at m_chunkBegin[c]
    std::vector<uint64_t> m_cellBase;    ///< the stretch's lines of cell k start at m_cellBase[k]
    Buffer<LineFragment> m_fragments;
    Buffer<LineHit> m_entries;           ///< the stretch's lines, lattice point after lattice point
    Buffer<uint32_t> m_ends;             ///< per lattice point of the stretch: the end of its line in m_entries
    size_t m_begin = 0;                  ///< the stretch's first lattice point
    int m_stretches = 0;
    double m_gatherSeconds = 0, m_visitSeconds = 0;
};

}  // namespace

std::unique_ptr<VisibilityEngine> makeExactEngine(size_t mapBytes) { return std::make_unique<ExactEngine>(mapBytes); }

}  // namespace rb
