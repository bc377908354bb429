#pragma once
// Source of randomization points for an iteration (DESIGN §4). Operator B draws
// one 2-D point per iteration (the global direction). Sequences that are not
// random (Halton, Hammersley, ...) implement the same interface.

#include "rb/core/vec.h"
#include "rb/sampling/rng.h"

#include <memory>
#include <string>

namespace rb {

class PointSequence {
public:
    virtual ~PointSequence() = default;
    /// The next point in [0,1)^2.
    virtual Vec2 next2D() = 0;
    virtual std::string name() const = 0;
};

/// The default: independent PCG32 points.
class PcgSequence final : public PointSequence {
public:
    explicit PcgSequence(uint64_t seed) : m_rng(seed, 0x5e9) {}
    Vec2 next2D() override { return m_rng.next2D(); }
    std::string name() const override { return "pcg"; }

private:
    Rng m_rng;
};

}  // namespace rb
