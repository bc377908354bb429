#pragma once
// Source of randomization points for an iteration (SK98 §6.1). Operator B draws
// one 2-D point per iteration (the global direction), operator A one 6-D point
// per step (light_vertex.h). Sequences that are not random (Halton, Hammersley,
// ...) implement the same interface.

#include "rb/core/vec.h"
#include "rb/sampling/rng.h"
#include "rb/sampling/streams.h"

#include <memory>
#include <span>
#include <string>

namespace rb {

class PointSequence {
public:
    /// The most coordinates one point may have (operator A takes 6).
    static constexpr size_t kMaxDimensions = 8;

    virtual ~PointSequence() = default;
    /// The next point in [0,1)^n, n = out.size() in [1, kMaxDimensions]. Each
    /// sequence defines its n-dimensional points so that n = 2 gives its 2-D
    /// points (and the first coordinates of a longer point are a shorter one's).
    virtual void next(std::span<float> out) = 0;
    /// The next point in [0,1)^2, what operator B draws per iteration.
    Vec2 next2D() {
        float v[2];
        next(v);
        return {v[0], v[1]};
    }
    virtual std::string name() const = 0;

    /// Its position, so that a copy made with the same seed that loads it
    /// draws the same points next (a checkpoint, render/checkpoint.h). The
    /// name goes first: a checkpoint of another sequence is refused.
    void saveState(StateWriter& out) const {
        out.text("name", name());
        saveFields(out);
    }
    void loadState(StateReader& in) {
        const std::string saved = in.text("name");
        if (saved != name()) in.fail("name", "is sequence \"" + saved + "\", this run draws from \"" + name() + "\"");
        loadFields(in);
    }

protected:
    virtual void saveFields(StateWriter& out) const = 0;
    virtual void loadFields(StateReader& in) = 0;
};

/// The default: independent PCG32 values, one per coordinate.
class PcgSequence final : public PointSequence {
public:
    explicit PcgSequence(uint64_t seed) : m_rng(seed, streams::kPcgSequence) {}
    void next(std::span<float> out) override {
        for (float& x : out) x = m_rng.next1D();
    }
    std::string name() const override { return "pcg"; }

protected:
    void saveFields(StateWriter& out) const override { m_rng.saveState(out); }
    void loadFields(StateReader& in) override { m_rng.loadState(in); }

private:
    Rng m_rng;
};

}  // namespace rb
