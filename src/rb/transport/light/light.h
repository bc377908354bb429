#pragma once
// Operator A of SK98 §4 (a single ray per iteration carrying the whole power of
// the current radiance, SK98 §4) and classic light tracing with Russian
// roulette, both as Integrators for the render loop.
//
// Both methods average over a FIXED number of independent chains, each with its
// own rb::Rng(seed, chain) and its own splat list merged in chain order, so a
// seed gives bit-identical images for any thread count.

#include "rb/core/option_table.h"
#include "rb/render/integrator.h"
#include "rb/render/settings.h"
#include "rb/sampling/sequence.h"
#include "rb/scene/scene.h"

#include <cstdint>
#include <memory>
#include <string>

namespace rb {

struct LightOptions {
    /// Independent chains (walk streams); 0: 64. Fixed, so results do not depend on threads.
    int chains = 0;
    /// Per chain and iterate() call: transport rays (--method light) or light paths
    /// started (--method lighttrace). 0: auto, about image pixels / chains.
    int raysPerIteration = 0;
    /// Primary rays per pixel for the deterministic emitter image M·Le; 0: 16 (4x4 jittered
    /// strata). Pixels at emitter edges always get 32x32 strata (direct_view.h).
    int directSamplesPerPixel = 0;
    /// --method light only: D of D-step iteration [SK98 §2.1.2; single_ray.h];
    /// 1 = normal iteration.
    int walkLength = 1;

    int resolvedChains() const { return chains > 0 ? chains : 64; }
    int resolvedRaysPerIteration(int pixels) const;
    int resolvedDirectSamples() const { return directSamplesPerPixel > 0 ? directSamplesPerPixel : 16; }
    /// "chains=64 raysPerIteration=auto(36) directSpp=16".
    std::string describe() const;
};

/// The light methods' parameters (CLI --NAME, render block, keywords). The
/// light method's iteration scheme and D (its walkLength) are read with the
/// bundle's scheme parameters (methods.cpp).
inline const OptionTable<LightOptions>& lightParameters() {
    using O = LightOptions;
    static const OptionTable<O> table = {
        numberOption<O>("chains", &O::chains, 0, 65536, "independent chains (0 = 64)"),
    };
    return table;
}

/// --method light: SK98 §4 stochastic iteration with one ray per step.
/// With `points`, the sequence experiment's form [SK98 §6.1]: a single chain
/// (the paper's "single walk") whose randomization points, one 6-D point per
/// step (single_ray.h), all come from that sequence; options.chains is ignored.
std::unique_ptr<Integrator> makeSingleRayIntegrator(const Scene& scene, const RenderSettings& settings,
                                                    const LightOptions& options = {},
                                                    std::unique_ptr<PointSequence> points = nullptr);
/// --method lighttrace: independent light paths with Russian roulette.
std::unique_ptr<Integrator> makeLightTracer(const Scene& scene, const RenderSettings& settings,
                                            const LightOptions& options = {});

/// What the chains of a light integrator did so far (all iterations, burn-in included).
struct ChainStats {
    int64_t rays = 0;          ///< transport rays traced (shadow rays to the eye not counted)
    int64_t eyeConnections = 0;  ///< vertices tried against the eye (at most one shadow ray each)
    int64_t walks = 0;         ///< walks started at the emitters (restarts of the chain)
    int64_t splats = 0;        ///< vertices that reached a pixel
    /// Largest luminance of the power carried to a hit point, over all chains and steps.
    double maxCarriedLuminance = 0;

    void saveState(StateWriter& out) const;
    void loadState(StateReader& in);
};

/// Statistics of an integrator made by makeSingleRayIntegrator() or makeLightTracer();
/// RB_CHECK-fails for any other integrator.
ChainStats lightChainStats(const Integrator& integrator);

}  // namespace rb
