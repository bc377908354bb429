#include "rb/transport/path_tracer/path_kernel.h"

#include "rb/core/frame.h"
#include "rb/geometry/ray_caster.h"
#include "rb/sampling/mis.h"

#include <cmath>

namespace rb {

namespace {

/// Shading frame at a hit point, with the geometric normal that decides sides.
struct Vertex {
    Vec3 p;
    Vec3 ng;      ///< geometric normal, the side test for spawning rays
    Frame frame;  ///< around the shading normal; BSDFs work in this frame
    const Bsdf* bsdf;
};

/// Light-leak guard: a direction must lie on the same side of the surface with
/// respect to the shading and the geometric normal. Where interpolated normals
/// disagree with the true surface, the BSDF would otherwise reflect light that
/// arrives from behind the geometry (or send rays into it) [Veach 1997, §5.3].
/// Applied to wo, to every sampled wi and to every NEE direction, so both MIS
/// strategies integrate the same (masked) integrand and stay unbiased for it.
bool sidesAgree(Vec3 wWorld, Vec3 ng, float cosShading) {
    float cosGeometric = dot(wWorld, ng);
    return cosGeometric * cosShading > 0;
}

/// Next-event estimation at v: one point on the emitters, weighted by MIS against
/// the BSDF sampling that could have found the same emitter point.
Rgb sampleDirectLight(const Scene& scene, const Vertex& v, Vec3 woLocal, Rng& rng, PathStats& stats) {
    EmitterConnection c = connectToEmitter(scene.emitters(), v.p, rng);
    if (!c.valid()) return {};
    const Vec3 wi = c.wi;
    Vec3 wiLocal = v.frame.toLocal(wi);
    if (!sidesAgree(wi, v.ng, wiLocal.z)) return {};
    Rgb f = v.bsdf->eval(wiLocal, woLocal);
    if (f.isBlack()) return {};
    ++stats.rays;
    ++stats.shadowRays;
    if (scene.rays().occluded(spawnRayTo(v.p, v.ng, c.sample.p, c.sample.n))) return {};
    const float pdfLightW = c.pdfW;
    float pdfBsdfW = v.bsdf->pdfW(wiLocal, woLocal);
    float weight = powerHeuristic(pdfLightW, pdfBsdfW);
    return c.Le * f * (std::fabs(wiLocal.z) * weight / pdfLightW);
}

}  // namespace

Rgb estimateRadiance(const Scene& scene, const Ray& cameraRay, const PathTracerOptions& options, Rng& rng,
                     PathStats& stats) {
    const int maxDepth = options.maxDepth > 0 ? options.maxDepth : kSafetyDepth;
    const bool nee = options.nee && !scene.emitters().empty();
    Rgb radiance;
    Rgb beta(1.0f);
    Ray ray = cameraRay;
    float prevPdfW = 0;  // solid-angle pdf of the BSDF sample that produced `ray`
    Vec3 prevP;          // the vertex it left from (before the spawn offset)

    // `depth` = number of segments of the path so far, the current ray included.
    for (int depth = 1;; ++depth) {
        ++stats.rays;
        std::optional<Hit> hit = scene.rays().intersect(ray);
        if (!hit) {
            // The environment is not sampled by NEE, so BSDF sampling takes it whole.
            radiance += beta * scene.environment();
            break;
        }
        const Patch& patch = scene.patch(hit->patch);
        const Vec3 p = patch.point(hit->bary);
        Vec3 wo = -ray.d;

        // Emission found by the camera ray (counts whole) or by BSDF sampling
        // (MIS-weighted against the NEE of the previous vertex).
        Rgb Le = scene.emitted(hit->patch, wo);
        if (!Le.isBlack()) {
            float weight = 1.0f;
            if (depth > 1 && nee) {
                // The density NEE at prevP has for this point, measured from the
                // same (unoffset) vertex as sampleDirectLight, so the two MIS
                // weights of a path sum to exactly 1.
                Vec3 toPrev = prevP - p;
                float dist2 = lengthSquared(toPrev);
                float cosLight = dot(toPrev, patch.ng) / std::sqrt(dist2);
                float pdfLightW = cosLight > 0 ? scene.emitters().pdfA(hit->patch) * dist2 / cosLight : 0.0f;
                weight = powerHeuristic(prevPdfW, pdfLightW);
            }
            radiance += beta * Le * weight;
        }
        if (depth >= maxDepth) break;

        Vertex v{p, patch.ng, Frame(patch.shadingNormal(hit->bary)),
                 scene.materialOf(hit->patch).bsdf.get()};
        Vec3 woLocal = v.frame.toLocal(wo);
        if (!sidesAgree(wo, v.ng, woLocal.z)) break;

        // Direct light: a path of depth + 1 segments ending on an emitter.
        if (nee) radiance += beta * sampleDirectLight(scene, v, woLocal, rng, stats);

        // BSDF sampling of the next segment; weight = f |cos θi| / pdfW.
        float uLobe = rng.next1D();
        Vec2 uDir = rng.next2D();
        std::optional<BsdfSample> bs = v.bsdf->sample(woLocal, uLobe, uDir);
        if (!bs || !(bs->pdfW > 0) || bs->weight.isBlack()) break;
        Vec3 wi = v.frame.toWorld(bs->wi);
        if (!sidesAgree(wi, v.ng, bs->wi.z)) break;
        beta *= bs->weight;
        prevPdfW = bs->pdfW;
        prevP = v.p;

        // Russian roulette, survival q = min(1, max β); β/q keeps it unbiased.
        if (depth >= options.rrStartDepth) {
            float q = std::min(1.0f, beta.maxComponent());
            if (!(rng.next1D() < q)) break;
            beta *= 1.0f / q;
        }
        // The geometric normal decides the side: transmitted rays start below it.
        ray = spawnRay(v.p, v.ng, wi);
    }
    return radiance;
}

}  // namespace rb
