#include "rb/transport/bundle/bundle_iteration.h"

#include "rb/core/check.h"
#include "rb/core/parameters.h"
#include "rb/sampling/sequences.h"
#include "rb/sampling/warp.h"
#include "rb/transport/bundle/reflection.h"
#include "rb/sampling/streams.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <optional>

namespace rb {


std::vector<BundleMaterial> bundleMaterials(const Scene& scene, const std::vector<uint8_t>& shadow) {
    std::vector<BundleMaterial> out;
    for (size_t i = 0; i < scene.materials().size(); ++i) {
        const Material& m = scene.materials()[i];
        BundleMaterial b;
        b.bsdf = m.bsdf.get();
        RB_CHECK(b.bsdf != nullptr);
        b.emission = m.emission;
        // Emitters served by shadow rays send only their reflected light along
        // the global lines: their Le reaches the receivers as D (direct_light.h).
        b.transported = shadow[i] ? Rgb() : m.emission;
        b.diffuse = b.bsdf->isDiffuse();
        b.pointSymmetric = b.bsdf->pointSymmetric();
        if (b.diffuse) b.diffuseF = b.bsdf->eval({0, 0, 1}, {0, 0, 1});
        out.push_back(b);
    }
    return out;
}

namespace {

PatchGeometry sceneGeometry(const Scene& scene, const std::vector<uint8_t>& shadowMaterial) {
    PatchGeometry g = PatchGeometry::build(scene.patches());
    g.materials = bundleMaterials(scene, shadowMaterial);
    return g;
}

}  // namespace

BundleIteration::BundleIteration(const Scene& scene, const RenderSettings& settings, const BundleOptions& options,
                                 std::unique_ptr<PointSequence> directions)
    : m_scene(scene),
      m_options(options),
      m_weight(transferWeight(options.twoWay)),
      m_seed(settings.seed),
      m_mapResolution(options.mapResolution > 0 ? options.mapResolution
                                                : defaultMapResolution(scene.patches().size())),
      m_transferMapResolution(options.transferMapResolution > 0 ? options.transferMapResolution
                                                                : defaultTransferMapResolution(m_mapResolution)),
      m_shadowMaterial(shadowMaterials(scene, options)),
      m_geometry(sceneGeometry(scene, m_shadowMaterial)),
      m_directions(directions ? std::move(directions) : std::make_unique<EpochStrataSequence>(
                                                   settings.seed, kEpochStrataPerSide, kEpochStrataStreams)),
      m_rasterRng(settings.seed, streams::kRaster),
      m_engine(options.engine == BundleOptions::Engine::Exact ? makeExactEngine(mapMemoryBytes(options))
                                                               : makePainterEngine()),
      m_eye(scene, m_geometry, EyeSampling::from(options), settings.seed) {
    if (options.direct == BundleOptions::Direct::Shadow) {
        m_direct = std::make_unique<DirectLight>(scene, m_geometry, m_shadowMaterial, settings.seed);
        if (!m_direct->active()) m_direct.reset();  // no emitter small enough: the pure method
    }
    if (options.scheme == BundleOptions::Scheme::Semi) requireDiffuseForSemi(scene);
    if (options.scheme == BundleOptions::Scheme::DStep && options.walkLength < 1)
        throw ParameterError("walk-length", "D-step iteration needs D >= 1, got " + std::to_string(options.walkLength));
    const size_t n = m_geometry.size();
    if (options.scheme == BundleOptions::Scheme::Semi) m_average.resize(n);
    m_L.resize(n);
    m_I.resize(n);
    const size_t pixels = size_t(m_eye.width()) * size_t(m_eye.height());
    m_bundleSum = ImageSum(pixels);
    if (m_direct) m_directSum = ImageSum(pixels);
    if (options.gather == BundleOptions::Gather::Line && m_engine->ordersLines()) m_gatherSum = ImageSum(pixels);
    if (m_options.finalGather == BundleOptions::FinalGatherMode::Auto)
        m_options.finalGather = defaultFinalGather(pixels, m_mapResolution, n) ? BundleOptions::FinalGatherMode::On
                                                                            : BundleOptions::FinalGatherMode::Off;
    if (m_options.finalGather == BundleOptions::FinalGatherMode::On) {
        m_finalGather = std::make_unique<FinalGather>(scene, m_geometry, m_direct.get());
        m_finalSum = ImageSum(pixels);
        // Sized here, so that a checkpoint's fields have their size to match.
        m_indirect.resize(m_geometry, options.scheme == BundleOptions::Scheme::DStep ? options.walkLength : 1);
    }
    if (options.gatherEvery < 0)
        throw ParameterError("gather-every", "must be >= 0, got " + std::to_string(options.gatherEvery));
    if (options.gatherFrom < 0)
        throw ParameterError("gather-from", "must be >= 0, got " + std::to_string(options.gatherFrom));
    if (m_options.gatherEvery == 0) m_options.gatherEvery = defaultGatherEvery(pixels, m_mapResolution);
    if (options.eyeDirectEvery < 1)
        throw ParameterError("eye-direct-every", "must be >= 1, got " + std::to_string(options.eyeDirectEvery));
    if (options.patchDirectEvery < 1)
        throw ParameterError("patch-direct-every", "must be >= 1, got " + std::to_string(options.patchDirectEvery));
    // L_0 = Le (transported part, plus the direct light D), known along the
    // first pair ±d_1 only: the reflection of m_I, still black.
    m_d = uniformSphere(m_directions->next2D());
    m_L.rounding = streams::radianceRounding(m_seed, 0, 0);
    if (m_direct) m_direct->patchDirect(m_d, 0, m_L, directAverage());
    m_L.rounding = streams::radianceRounding(m_seed, 0, 1);
    reflect(m_geometry, m_I, m_d, m_d, m_weight, m_options.twoWay, m_L, m_direct ? &m_L : nullptr);
}

MapFrame BundleIteration::nextMapFrame(int resolution) {
    float angle = kTwoPi * m_rasterRng.next1D();
    Vec2 jitter = m_rasterRng.next2D();
    return makeMapFrame(m_d, m_geometry.center, m_geometry.radius, resolution, angle, jitter);
}

void BundleIteration::step(bool estimateImage) {
    using Clock = std::chrono::steady_clock;
    // D-step: iteration k of a walk (k = 0 at its start) transports
    // T*_k...T*_1 (Le + C), and the walk's estimate is M Le plus the D bundle
    // terms, against one full estimate per iteration in normal iteration. Adding
    // M Le (the eye's emission and direct light) every iteration and D times the
    // bundle term, and averaging over iterations, gives the average over walks
    // [SK98 eq. 23] with D emission samples per walk instead of one.
    const bool dstep = m_options.scheme == BundleOptions::Scheme::DStep;
    const int64_t D = dstep ? m_options.walkLength : 1;
    const bool walkStart = m_iterations % D == 0;
    if (dstep && m_bundleSum.count == 0 && !walkStart) estimateImage = false;

    // 1–2. Visibility map and transfer along ±d. The eye's per-point gather
    // reads the lines during the transfer, which may keep only a stretch of
    // them at a time (LineVisitor).
    const bool lines = m_options.gather == BundleOptions::Gather::Line && m_engine->ordersLines();
    const int64_t sinceGather = m_bundleSum.count - m_options.gatherFrom;
    const bool gathers = estimateImage && lines && sinceGather >= 0 && sinceGather % m_options.gatherEvery == 0;
    if (estimateImage) {
        auto t0 = Clock::now();
        m_eye.beginEstimate(m_bundleSum.count, m_bundleSum.sums);
        m_times.image += secondsSince(t0);
    }
    MapFrame map = nextMapFrame(gathers ? m_mapResolution : m_transferMapResolution);
    TransferJob job{m_geometry, map, m_L, m_scene.environment(), m_options.twoWay};
    std::optional<GatherLines> lineSet;
    EyeGatherPass gather;
    if (gathers) {
        // Braces: clang 15 has no aggregate initialization from parentheses.
        lineSet.emplace(GatherLines{map, m_geometry, m_L, m_scene.environment(),
                                    gatherRadius(m_options.gatherRadius, m_gatherSum.count)});
        gather = {&*lineSet, &m_gatherSum.sums, m_gatherSum.count};
        auto t0 = Clock::now();
        job.lineVisitor = m_eye.beginLineGather(gather);
        m_times.image += secondsSince(t0);
    }
    m_engine->transfer(job, m_I, m_times);
    if (job.lineVisitor) m_times.image += m_eye.lineGatherSeconds();

    // 4. Image estimate from I, before I is reflected away.
    if (estimateImage) {
        auto t0 = Clock::now();
        EyeFinalGatherPass final;
        if (m_finalGather) {
            // With D-step the eye weighs I by D·w (below); the cache must too.
            m_indirect.add(m_geometry, m_I, m_d, float(D) * m_weight, m_options.twoWay, int(D));
            const int64_t since = m_bundleSum.count - m_options.finalGatherFrom;
            // Not before the cache holds a complete walk (D-step): an empty one reads black.
            if (since >= 0 && since % m_options.finalGatherEvery == 0 && m_indirect.count > 0)
                final = {m_finalGather.get(), &m_indirect, &m_finalSum.sums, m_finalSum.count, m_seed};
        }
        EyeDirectPass direct;
        if (m_direct && m_bundleSum.count % m_options.eyeDirectEvery == 0)
            direct = {m_direct.get(), m_directSum.count, &m_directSum.sums};
        m_eye.accumulate(m_I, m_d, float(D) * m_weight, m_options.twoWay, m_bundleSum.count, m_bundleSum.sums, direct,
                         gather, final);
        if (gather.lines) ++m_gatherSum.count;
        if (final.gather) ++m_finalSum.count;
        ++m_bundleSum.count;
        if (direct.light) ++m_directSum.count;
        m_times.image += secondsSince(t0);
    }

    // 3. Next direction, a fresh direct-light estimate toward it, then reflect into it.
    // The source Le + D enters every iteration, or with D-step where the next walk starts.
    // D is written into L, whose values along ±d nothing reads any more, and
    // the reflection adds to it: no plane of its own (docs/performance.md, memory).
    Vec3 next = uniformSphere(m_directions->next2D());
    const bool withSource = (m_iterations + 1) % D == 0;
    if (m_direct && withSource) {
        auto t2 = Clock::now();
        const bool sampleAveraged = (m_iterations + 1) % (int64_t(D) * m_options.patchDirectEvery) == 0;
        m_L.rounding = streams::radianceRounding(m_seed, uint64_t(m_iterations + 1), 0);
        m_direct->patchDirect(next, m_iterations + 1, m_L, directAverage(), sampleAveraged);
        m_times.direct += secondsSince(t2);
    }
    auto t1 = Clock::now();
    const PatchRadiance* direct = m_direct ? &m_L : nullptr;
    m_L.rounding = streams::radianceRounding(m_seed, uint64_t(m_iterations + 1), 1);
    if (m_options.scheme == BundleOptions::Scheme::Semi) {
        // α_n = 1/n over the estimated iterations; 1 (normal iteration) during burn-in.
        const float alpha = estimateImage ? 1.0f / float(m_bundleSum.count) : 1.0f;
        semiIterate(m_geometry, m_I, m_d, next, m_weight, m_options.twoWay, direct, alpha, m_average, m_L);
    } else {
        reflect(m_geometry, m_I, m_d, next, m_weight, m_options.twoWay, m_L, direct, withSource);
    }
    m_d = next;
    m_times.reflection += secondsSince(t1);
    ++m_iterations;
}

void BundleIteration::saveState(StateWriter& out) const {
    out.value("iterations", m_iterations);
    out.value("d", m_d);
    out.values("L.plus", m_L.plus);
    out.values("L.minus", m_L.minus);
    out.values("I.plus", m_I.plus);
    out.values("I.minus", m_I.minus);
    {
        // A slot as its three floats and its word (DirectAverage::Slot).
        const auto& slots = m_directAverage.slots;
        std::vector<Vec3> v(slots.size());
        std::vector<uint32_t> word(slots.size());
        for (size_t i = 0; i < slots.size(); ++i) {
            v[i] = {slots[i].v[0], slots[i].v[1], slots[i].v[2]};
            word[i] = slots[i].word;
        }
        out.values("direct-average.slot-v", v);
        out.values("direct-average.slot-word", word);
        out.value("direct-average.seconds", uint64_t(m_directAverage.second.size()));
        out.values("direct-average.second", m_directAverage.second);
        out.values("direct-average.last-emission", m_directAverage.lastEmission);
        out.value("direct-average.count", m_directAverage.count);
    }
    out.values("semi-average.front", m_average.front);
    out.values("semi-average.back", m_average.back);
    out.state("bundle-sum", m_bundleSum);
    out.state("direct-sum", m_directSum);
    out.state("gather-sum", m_gatherSum);
    out.values("indirect-average.front", m_indirect.front);
    out.value("indirect-average.backs", uint64_t(m_indirect.back.size()));
    out.values("indirect-average.back-patch", m_indirect.backPatches());
    out.values("indirect-average.back", m_indirect.back);
    out.value("indirect-average.count", m_indirect.count);
    out.values("indirect-average.walk-front", m_indirect.walkFront);
    out.values("indirect-average.walk-back", m_indirect.walkBack);
    out.value("indirect-average.walk-count", m_indirect.walkCount);
    out.state("final-sum", m_finalSum);
    out.state("directions", *m_directions);
    out.state("raster", m_rasterRng);
    out.state("eye", m_eye);
}

void BundleIteration::loadState(StateReader& in) {
    m_iterations = in.value<int64_t>("iterations");
    if (m_iterations < 0) in.fail("iterations", "is negative");
    m_d = in.value<Vec3>("d");
    in.values("L.plus", m_L.plus);
    in.values("L.minus", m_L.minus);
    in.values("I.plus", m_I.plus);
    in.values("I.minus", m_I.minus);
    {
        // The direct average has the patch count with shadow rays (the
        // constructor's first patchDirect sized it), none without; its
        // layout must be one this scene gives (DirectLight::fits).
        auto& slots = m_directAverage.slots;
        std::vector<Vec3> v(slots.size());
        std::vector<uint32_t> word(slots.size());
        in.values("direct-average.slot-v", v);
        in.values("direct-average.slot-word", word);
        for (size_t i = 0; i < slots.size(); ++i) slots[i] = {{v[i].x, v[i].y, v[i].z}, word[i]};
        const uint64_t seconds = in.value<uint64_t>("direct-average.seconds");
        if (seconds > slots.size()) in.fail("direct-average.seconds", "is more than the patches");
        m_directAverage.second.resize(size_t(seconds));
        in.values("direct-average.second", m_directAverage.second);
        in.values("direct-average.last-emission", m_directAverage.lastEmission);
        m_directAverage.count = in.value<int64_t>("direct-average.count");
        if (m_direct && !slots.empty() && !m_direct->fits(m_directAverage))
            in.fail("direct-average.slot-word", "does not match the scene's shadow emitters");
    }
    in.values("semi-average.front", m_average.front);
    in.values("semi-average.back", m_average.back);
    in.state("bundle-sum", m_bundleSum);
    m_eye.restore(m_bundleSum.count);
    in.state("direct-sum", m_directSum);
    in.state("gather-sum", m_gatherSum);
    in.values("indirect-average.front", m_indirect.front);
    const uint64_t backs = in.value<uint64_t>("indirect-average.backs");
    if (backs > m_geometry.size()) in.fail("indirect-average.backs", "is more than the patches");
    std::vector<uint32_t> backPatches(static_cast<size_t>(backs));
    m_indirect.back.resize(size_t(backs));
    in.values("indirect-average.back-patch", backPatches);
    in.values("indirect-average.back", m_indirect.back);
    if (!m_indirect.setBacks(backPatches)) in.fail("indirect-average.back-patch", "is not increasing patch numbers");
    m_indirect.count = in.value<int64_t>("indirect-average.count");
    in.values("indirect-average.walk-front", m_indirect.walkFront);
    in.values("indirect-average.walk-back", m_indirect.walkBack);
    m_indirect.walkCount = in.value<int64_t>("indirect-average.walk-count");
    if (m_indirect.count < 0 || m_indirect.walkCount < 0) in.fail("indirect-average.count", "is negative");
    in.state("final-sum", m_finalSum);
    in.state("directions", *m_directions);
    in.state("raster", m_rasterRng);
    in.state("eye", m_eye);
}

ImageSum BundleIteration::bundleSum() const {
    ImageSum sum = m_bundleSum;
    m_eye.addPending(sum.sums);
    return sum;
}

Film BundleIteration::image() const {
    const int64_t n = m_bundleSum.count;
    if (n == 0) return Film(m_eye.width(), m_eye.height());
    // The correction enters with weight N/(N + n0), N estimates after its
    // first pass (BundleOptions::gatherFrom, gatherShrink).
    const double n0 = double(m_options.gatherShrink);
    const double sinceGather = double(std::max<int64_t>(0, n - m_options.gatherFrom));
    const auto average = [](const ImageSum& s, double weight) { return s.count > 0 ? weight / double(s.count) : 0.0; };
    // The final gather enters with weight α = F/(F + n0) after F passes, the
    // bundle estimate (with its correction) with 1 - α (BundleOptions::finalGatherShrink).
    const double F = double(m_finalSum.count);
    const double alpha = F > 0 ? F / (F + double(m_options.finalGatherShrink)) : 0.0;
    const ImageSum bundle = bundleSum();
    return weightedImage(m_eye.width(), m_eye.height(),
                         {{&bundle, (1.0 - alpha) / double(n)},
                          {&m_directSum, average(m_directSum, 1.0)},
                          {&m_gatherSum, average(m_gatherSum, sinceGather > 0 ? (1.0 - alpha) * sinceGather / (sinceGather + n0) : 0.0)},
                          {&m_finalSum, average(m_finalSum, alpha)}});
}

std::vector<const ImageSum*> BundleIteration::imageSums() const {
    m_bundleView = bundleSum();  // the pointer outlives this call
    std::vector<const ImageSum*> parts{&m_bundleView};
    if (!m_directSum.empty()) parts.push_back(&m_directSum);
    if (!m_gatherSum.empty()) parts.push_back(&m_gatherSum);
    if (!m_finalSum.empty()) parts.push_back(&m_finalSum);
    return parts;
}

std::vector<double> BundleIteration::limitWeights() const {
    const double replaced = m_finalSum.empty() ? 1.0 : 0.0;
    std::vector<double> w{replaced};
    if (!m_directSum.empty()) w.push_back(1.0);
    if (!m_gatherSum.empty()) w.push_back(replaced);
    if (!m_finalSum.empty()) w.push_back(1.0);
    return w;
}

double BundleIteration::stateBytesPerPatch() const {
    const size_t n = m_geometry.size();
    if (n == 0) return 0;
    const size_t planes = m_I.plus.capacity() + m_I.minus.capacity() + m_average.front.capacity() + m_average.back.capacity();
    const size_t radiance = (m_L.plus.capacity() + m_L.minus.capacity()) * sizeof(PackedRgb);
    return double(planes * sizeof(Rgb) + radiance + m_directAverage.bytes() + m_indirect.bytes()) / double(n);
}

double BundleIteration::bytesPerPatch() const {
    const size_t n = m_geometry.size();
    if (n == 0) return 0;
    const size_t geometry = m_geometry.normals.capacity() * sizeof(Vec3) +
                            m_geometry.invArea.capacity() * sizeof(float) +
                            m_geometry.material.capacity() * sizeof(uint32_t);
    return stateBytesPerPatch() + double(geometry) / double(n);
}

}  // namespace rb
