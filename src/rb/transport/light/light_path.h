#pragma once
// Classic light tracing: independent walks from the emitters with Russian
// roulette, every hit splatted into the eye. The comparison for SK98 §4.
//
// A walk starts with W0 = Le π / pdfA (≈ Φe: the emitter sample ∝ power,
// direction ∝ cosθ). At each hit x it splats W, then survives with
// probability P = min(1, lum(W ⊙ a(x, ω)) / lum(W)) and continues with
// W ← W ⊙ (f cosθ/pdf) c_s / P. E[W'] = W ⊙ ∫ f cos c_s dω, so every bounce is
// unbiased per channel; for cosine-sampled Lambert lum(W) stays lum(W0).

#include "rb/transport/light/light.h"
#include "rb/transport/light/splat.h"

#include <vector>

namespace rb {

class LightPathChain {
public:
    LightPathChain(const Scene& scene, uint64_t seed, uint64_t stream);

    /// Traces one complete walk, appending its splats.
    void walk(std::vector<Splat>& splats);
    const ChainStats& stats() const { return m_stats; }
    /// Walks are independent: the generator and the statistics are all of it.
    void saveState(StateWriter& out) const {
        out.state("rng", m_rng);
        out.state("stats", m_stats);
    }
    void loadState(StateReader& in) {
        in.state("rng", m_rng);
        in.state("stats", m_stats);
    }

    /// Safety stop for albedo-1 scenes where roulette never ends a walk; the
    /// missing tail is below a_max^kMaxBounces.
    static constexpr int kMaxBounces = 10000;

private:
    const Scene* m_scene;
    Rng m_rng;
    ChainStats m_stats;
};

}  // namespace rb
