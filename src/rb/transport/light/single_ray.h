#pragma once
// One chain of SK98 §4's single-ray stochastic iteration.
//
// State: a point x_n that received power Φ_n from ω_n, or none. One step:
//   a      = albedo(x_n, ω_n)                        (RGB, Bsdf::albedo)
//   Φ_{n+1} = Φe + Φ_n ⊙ a,  q = lum(Φe) / lum(Φ_{n+1})  (q = 1 without a point)
//   with probability q: a ray from the emitters (point ∝ power, direction ∝ cosθ),
//   otherwise a ray from x_n with direction from Bsdf::sample(Importance);
//   trace it; the hit point receives the ray's power; splat it into the eye.
//
// Unbiasedness, per channel. L_n = Le + Φ_n δ(x - x_n) f(ω_n → ·) is a mixture of
// a continuous part (Le) and a point mass (x_n). Choosing the part with
// probability q / 1-q and then a ray (y, ω) with density p_e (emitters) or p_f
// (the BSDF sample), the weight
//     W = Le(y) cosθ / (q p_e)              (emitter branch)
//     W = Φ_n ⊙ f cosθ c_s / ((1-q) p_f)     (point branch; c_s: shading correction)
// satisfies E[W g(y, ω)] = ∫∫ L_n cosθ g for every g, the condition of SK98
// eq. 28, for ANY q in (0, 1) and any p_f that covers f. SK98's choice of q
// makes W = Φ_{n+1} exactly when p_e ∝ Le cosθ and p_f = f cosθ / a: then
// Le cosθ/p_e = Φe and Φ_n f cosθ c_s / p_f = Φ_n a, and dividing by q and 1-q
// gives Φ_{n+1} in both branches. With RGB power the branch probability must be
// a scalar (luminance) and the BSDF sample is not exactly ∝ f cosθ, so in
// general
//     W = Le(y)·π/pdfA / q,      W = Φ_n ⊙ (f cosθ/p_f) c_s · lum(Φ_{n+1}) / lum(Φ_n ⊙ a),
// which reduces to Φ_{n+1} in the exact case. The albedo only steers q.
//
// Bound. For Lambertian, cosine-sampled, flat surfaces lum(W) = lum(Φ_{n+1})
// exactly, so lum(W_{n+1}) = lum(Φe) + lum(W_n ⊙ a) ≤ lum(Φe) + a_max lum(W_n)
// ≤ lum(Φe)/(1 - a_max): the carried power never explodes.

#include "rb/transport/light/light.h"
#include "rb/sampling/sequence.h"
#include "rb/transport/light/splat.h"

#include <memory>
#include <optional>
#include <vector>

namespace rb {

class SingleRayChain {
public:
    /// The chain's random numbers come from rb::Rng(seed, stream) only.
    SingleRayChain(const Scene& scene, uint64_t seed, uint64_t stream, int walkLength = 1);
    /// The chain's randomization points come from `points`, one 6-D point per
    /// step [SK98 §6.1]: (branch, patch or lobe, point on the patch
    /// (2), direction (2)); a scatter step leaves the point's coordinates unused.
    SingleRayChain(const Scene& scene, std::unique_ptr<PointSequence> points, int walkLength = 1);

    /// One step: choose the ray, trace it, return the splat of the point it hit.
    /// D-step iteration (walkLength D > 1) [SK98 §2.1.2, eq. 23]: only a step at
    /// a walk start (every D-th) may restart at the emitters, by the rule above;
    /// the others carry the point on with certainty, Φ_{n+1} = Φ_n ⊙ f cos/p c_s,
    /// so the emission enters once per walk together with the last bounce of the
    /// previous one. The image then weights every splat by D (light.h).
    std::optional<Splat> step();
    /// Whether the next step starts a walk (always for normal iteration).
    bool atWalkStart() const { return m_steps % m_walkLength == 0; }
    /// Burn-in: true from the first walk start at or after the first call with
    /// `estimating` on; the step that follows is then counted in the image.
    bool countsNextStep(bool estimating) {
        if (estimating && !m_estimating && atWalkStart()) m_estimating = true;
        return m_estimating;
    }

    bool hasPoint() const { return m_point.has_value(); }
    /// The point holding the chain's power, if any.
    const std::optional<LightVertex>& point() const { return m_point; }
    /// Φ_n of the current point (zero without one).
    Rgb carriedPower() const { return m_point ? m_point->power : Rgb(); }
    const ChainStats& stats() const { return m_stats; }

    /// Coordinates of the randomization point of one step.
    static constexpr size_t kPointDimensions = 6;

    /// Its generator or sequence, steps, point and statistics (a checkpoint);
    /// loading needs a chain made for the same scene, stream and walk length.
    void saveState(StateWriter& out) const;
    void loadState(StateReader& in);

private:
    const Scene* m_scene;
    Rng m_rng;
    std::unique_ptr<PointSequence> m_points;  ///< null: the numbers come from m_rng
    int64_t m_walkLength = 1;
    int64_t m_steps = 0;
    bool m_estimating = false;
    float m_emittedLum;
    std::optional<LightVertex> m_point;
    ChainStats m_stats;
};

}  // namespace rb
