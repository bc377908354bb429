// The driver shared by --method light and --method lighttrace: fixed chains,
// per-chain splat lists merged in chain order, normal iteration averaging with
// burn-in [SK98 §2], plus the deterministic M·Le image.

#include "rb/transport/light/light.h"

#include "rb/core/check.h"
#include "rb/transport/light/direct_view.h"
#include "rb/transport/light/light_path.h"
#include "rb/transport/light/single_ray.h"
#include "rb/sampling/streams.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <type_traits>
#include <sstream>
#include <vector>

namespace rb {

int LightOptions::resolvedRaysPerIteration(int pixels) const {
    if (raysPerIteration > 0) return raysPerIteration;
    int c = resolvedChains();
    return std::max(1, (pixels + c - 1) / c);
}

std::string LightOptions::describe() const {
    std::ostringstream os;
    os << "chains=" << resolvedChains() << " raysPerIteration="
       << (raysPerIteration > 0 ? std::to_string(raysPerIteration) : "auto") << " directSpp=" << resolvedDirectSamples();
    if (walkLength > 1) os << " scheme=dstep walk-length=" << walkLength;
    return os.str();
}

void ChainStats::saveState(StateWriter& out) const {
    out.value("rays", rays);
    out.value("eye-connections", eyeConnections);
    out.value("walks", walks);
    out.value("splats", splats);
    out.value("max-carried-luminance", maxCarriedLuminance);
}

void ChainStats::loadState(StateReader& in) {
    rays = in.value<int64_t>("rays");
    eyeConnections = in.value<int64_t>("eye-connections");
    walks = in.value<int64_t>("walks");
    splats = in.value<int64_t>("splats");
    maxCarriedLuminance = in.value<double>("max-carried-luminance");
}

namespace {

class LightIntegratorBase : public Integrator {
public:
    virtual ChainStats stats() const = 0;
};

/// Advances one chain of either kind by `count` units, appending the splats of
/// the units that count in the image (none before `estimating`), and returns
/// how many did.
int64_t advance(SingleRayChain& chain, int count, std::vector<Splat>& out, bool estimating) {
    int64_t counted = 0;
    for (int i = 0; i < count; ++i) {
        const bool counts = chain.countsNextStep(estimating);  // D-step: from a walk start on
        std::optional<Splat> s = chain.step();
        if (!counts) continue;
        ++counted;
        if (s) out.push_back(*s);
    }
    return counted;
}
int64_t advance(LightPathChain& chain, int count, std::vector<Splat>& out, bool estimating) {
    std::vector<Splat> discard;
    for (int i = 0; i < count; ++i) chain.walk(estimating ? out : discard);
    return estimating ? count : 0;
}

template <class Chain>
class ChainIntegrator final : public LightIntegratorBase {
public:
    /// `chains` empty: options.resolvedChains() chains with streams 0, 1, ...
    ChainIntegrator(const Scene& scene, const RenderSettings& settings, const LightOptions& options,
                    std::string method, std::string unitOfWork, std::vector<Chain> chains = {})
        : m_settings(settings), m_options(options),
          m_walkLength(std::is_same_v<Chain, SingleRayChain> ? std::max(1, options.walkLength) : 1),
          m_method(std::move(method)),
          m_unitOfWork(std::move(unitOfWork)), m_chains(std::move(chains)) {
        const Camera& camera = scene.camera();
        m_pixels = size_t(camera.width()) * size_t(camera.height());
        if (m_chains.empty()) {
            const int count = options.resolvedChains();
            m_chains.reserve(size_t(count));
            for (int c = 0; c < count; ++c) {
                if constexpr (std::is_same_v<Chain, SingleRayChain>)
                    m_chains.emplace_back(scene, settings.seed, streams::lightChain(uint64_t(c)), options.walkLength);
                else
                    m_chains.emplace_back(scene, settings.seed, streams::lightChain(uint64_t(c)));
            }
        }
        // Rays per chain and iteration: about one per pixel over all chains.
        LightOptions perChain = options;
        perChain.chains = int(m_chains.size());
        m_perChain = perChain.resolvedRaysPerIteration(int(m_pixels));
        m_splats.resize(m_chains.size());
        m_countedNow.assign(m_chains.size(), 0);
        m_image = ImageSum(m_pixels);
        m_direct = directView(scene, settings.seed, options.resolvedDirectSamples());
    }

    void iterate(int64_t index) override {
        RB_CHECK(index == m_done);
        const int chains = int(m_chains.size());
        // One task per chain: each chain owns its Rng and its splat list.
        tbb::parallel_for(tbb::blocked_range<int>(0, chains, 1), [&](const tbb::blocked_range<int>& r) {
            for (int c = r.begin(); c < r.end(); ++c) {
                m_splats[size_t(c)].clear();
                // Burn-in: chains advance, nothing is averaged.
                m_countedNow[size_t(c)] =
                    advance(m_chains[size_t(c)], m_perChain, m_splats[size_t(c)], index >= m_settings.burnIn);
            }
        }, tbb::simple_partitioner());
        ++m_done;
        // Merge in chain order, then in step order: the sum is thread-count independent.
        for (size_t c = 0; c < m_chains.size(); ++c) {
            for (const Splat& s : m_splats[c])
                for (int ch = 0; ch < 3; ++ch) m_image.sums[3 * size_t(s.pixel) + size_t(ch)] += double(s.value[ch]);
            m_image.count += m_countedNow[c];
        }
    }

    Film image() const override {
        if (m_image.count == 0) return m_direct;
        // Normal iteration: P̃ = M Le + (1/K) Σ_k M T*_k L_{k-1}, K = counted units of all
        // chains; D-step: M Le + (D/K) Σ_k M T*_k Y_{k-1}, the average over walks.
        return weightedImage(m_direct.width(), m_direct.height(),
                             {{&m_image, double(m_walkLength) / double(m_image.count)}}, &m_direct);
    }
    std::vector<const ImageSum*> imageSums() const override { return {&m_image}; }
    /// K, the units of all chains that count (steps for light, paths for
    /// lighttrace, after burn-in): the image is M·Le + (D/K)·Σ splats, so runs
    /// weighted by K pool their splats (and average their M·Le images).
    int64_t estimateCount() const override { return m_image.count; }

    std::string unitName() const override { return "iterations"; }

    std::string describe() const override {
        std::ostringstream os;
        os << m_method << ": " << m_chains.size() << (m_chains.size() == 1 ? " chain x " : " chains x ") << m_perChain << ' ' << m_unitOfWork
           << " per iteration (" << m_options.describe() << "), seed=" << m_settings.seed
           << " burnIn=" << m_settings.burnIn
           << ", M*Le from " << m_options.resolvedDirectSamples() << " jittered primary rays/pixel ("
           << kEdgeStrata * kEdgeStrata << " at emitter edges)"
           << ", shading normals: Veach adjoint correction (exactly 1 on flat patches)"
           << ", environment light emitted through the bounding sphere's disk";
        return os.str();
    }

    // The emitter image M·Le is computed from the scene alone, and the splat
    // lists live within one iterate(): neither is state.
    void saveState(StateWriter& out) const override {
        out.value("done", m_done);
        out.state("image", m_image);
        out.value("chains", uint64_t(m_chains.size()));
        for (size_t c = 0; c < m_chains.size(); ++c) out.state("chain" + std::to_string(c), m_chains[c]);
    }
    void loadState(StateReader& in) override {
        m_done = in.value<int64_t>("done");
        if (m_done < 0) in.fail("done", "is negative");
        in.state("image", m_image);
        if (in.value<uint64_t>("chains") != m_chains.size()) in.fail("chains", "differs from this run's chain count");
        for (size_t c = 0; c < m_chains.size(); ++c) in.state("chain" + std::to_string(c), m_chains[c]);
    }

    ChainStats stats() const override {
        ChainStats total;
        for (const Chain& c : m_chains) {
            const ChainStats& s = c.stats();
            total.rays += s.rays;
            total.eyeConnections += s.eyeConnections;
            total.walks += s.walks;
            total.splats += s.splats;
            total.maxCarriedLuminance = std::max(total.maxCarriedLuminance, s.maxCarriedLuminance);
        }
        return total;
    }

private:
    RenderSettings m_settings;
    LightOptions m_options;
    int64_t m_walkLength = 1;  ///< D of D-step iteration (single ray only); 1 = normal
    std::string m_method, m_unitOfWork;
    size_t m_pixels = 0;
    int m_perChain = 1;
    std::vector<Chain> m_chains;
    std::vector<std::vector<Splat>> m_splats;
    ImageSum m_image;  ///< the splats' sums; count = units of all chains in the image
    Film m_direct;
    std::vector<int64_t> m_countedNow;  ///< per chain, units counted in the last iterate()
    int64_t m_done = 0;
};

}  // namespace

std::unique_ptr<Integrator> makeSingleRayIntegrator(const Scene& scene, const RenderSettings& settings,
                                                    const LightOptions& options,
                                                    std::unique_ptr<PointSequence> points) {
    std::string method = "light (SK98 sec. 4 single-ray stochastic iteration)";
    std::vector<SingleRayChain> chains;
    if (points) {
        method += ", points from sequence " + points->name();
        chains.emplace_back(scene, std::move(points), options.walkLength);
    }
    return std::make_unique<ChainIntegrator<SingleRayChain>>(
        scene, settings, options, method, "transport rays (+1 shadow ray to the eye each)", std::move(chains));
}

std::unique_ptr<Integrator> makeLightTracer(const Scene& scene, const RenderSettings& settings,
                                            const LightOptions& options) {
    RB_CHECK(options.walkLength <= 1);  // independent walks have no iteration scheme
    return std::make_unique<ChainIntegrator<LightPathChain>>(
        scene, settings, options, "lighttrace (independent light paths, Russian roulette)",
        "light paths (a shadow ray to the eye per vertex)");
}

ChainStats lightChainStats(const Integrator& integrator) {
    const auto* light = dynamic_cast<const LightIntegratorBase*>(&integrator);
    RB_CHECK(light != nullptr);
    return light->stats();
}

}  // namespace rb
