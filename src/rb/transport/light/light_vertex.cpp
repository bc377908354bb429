#include "rb/transport/light/light_vertex.h"

#include "rb/core/check.h"
#include "rb/core/math.h"
#include "rb/sampling/warp.h"

#include <algorithm>
#include <cmath>

namespace rb {

LightVertex makeLightVertex(const Scene& scene, const Ray& ray, const Hit& hit, Rgb power) {
    const Patch& patch = scene.patch(hit.patch);
    LightVertex v;
    v.patch = hit.patch;
    v.p = patch.point(hit.bary);
    v.ng = patch.ng;
    // Flat patches take ng itself, so the correction below is exactly 1 and the
    // carried power follows SK98's recursion to the last bit [SK98 §4].
    v.flat = patch.n[0] == patch.ng && patch.n[1] == patch.ng && patch.n[2] == patch.ng;
    v.ns = v.flat ? patch.ng : patch.shadingNormal(hit.bary);
    v.frame = Frame(v.ns);
    v.bsdf = scene.materialOf(hit.patch).bsdf.get();
    RB_CHECK(v.bsdf != nullptr);
    v.wArrive = -ray.d;
    v.power = power;
    return v;
}

void LightVertex::saveState(StateWriter& out) const {
    out.value("patch", patch);
    out.value("p", p);
    out.value("ng", ng);
    out.value("ns", ns);
    out.values("frame", std::vector<Vec3>{frame.s, frame.t, frame.n});
    out.value("arrive", wArrive);
    out.value("power", power);
    out.value("flat", flat);
}

void LightVertex::loadState(StateReader& in, const Scene& scene) {
    patch = in.value<uint32_t>("patch");
    if (patch >= scene.patches().size())
        in.fail("patch", std::to_string(patch) + " is not a patch of the scene (" +
                             std::to_string(scene.patches().size()) + " patches)");
    p = in.value<Vec3>("p");
    ng = in.value<Vec3>("ng");
    ns = in.value<Vec3>("ns");
    std::vector<Vec3> axes(3);
    in.values("frame", axes);
    frame.s = axes[0], frame.t = axes[1], frame.n = axes[2];
    wArrive = in.value<Vec3>("arrive");
    power = in.value<Rgb>("power");
    flat = in.flag("flat");
    bsdf = scene.materialOf(patch).bsdf.get();
}

float shadingCorrection(const LightVertex& v, Vec3 wNext) {
    if (v.flat) return 1.0f;
    float den = std::fabs(dot(v.wArrive, v.ng)) * std::fabs(dot(wNext, v.ns));
    if (!(den > 0)) return 0.0f;
    return std::fabs(dot(v.wArrive, v.ns)) * std::fabs(dot(wNext, v.ng)) / den;
}

namespace {

/// The radius of the environment's emitting disk: the bounding sphere, enlarged
/// so that no origin lies inside the scene's bounding box.
float environmentRadius(const Scene& scene) {
    const float r = scene.bounds().boundingRadius();
    return 1.01f * r + 1e-4f;
}

}  // namespace

Rgb environmentPower(const Scene& scene) {
    const Rgb le = scene.environment();
    if (le.isBlack() || scene.patches().empty()) return {};
    const float R = environmentRadius(scene);
    return le * (kFourPi * kPi * R * R);
}

Rgb sourcePower(const Scene& scene) { return scene.emittedPower() + environmentPower(scene); }

std::optional<EmitterRay> sampleEmitterRay(const Scene& scene, Rng& rng) {
    if (!(sourcePower(scene).luminance() > 0)) return std::nullopt;  // draws nothing, as before
    const float uPatch = rng.next1D();
    const Vec2 uPoint = rng.next2D();
    return sampleEmitterRay(scene, uPatch, uPoint, rng.next2D());
}

std::optional<EmitterRay> sampleEmitterRay(const Scene& scene, float uPatch, Vec2 uPoint, Vec2 uDir) {
    const Rgb env = environmentPower(scene);
    const float envLum = env.luminance(), totalLum = envLum + scene.emittedPower().luminance();
    if (!(totalLum > 0)) return std::nullopt;
    const float pEnv = envLum / totalLum;
    if (uPatch < pEnv) {
        // Radiance Le_env along t through the disk: weight Le_env / (pdf_t pdf_disk pEnv).
        const Vec3 t = uniformSphere(uDir);
        const Frame frame(t);
        const float R = environmentRadius(scene);
        const Vec2 disk = concentricDisk(uPoint);
        const Vec3 o = scene.bounds().center() - R * t + R * (disk.x * frame.s + disk.y * frame.t);
        return EmitterRay{Ray{o, t}, env / pEnv};
    }
    const EmitterSampler& emitters = scene.emitters();
    if (emitters.empty()) return std::nullopt;
    // Reuse the choice's remainder for the patch (uniform on [0,1) again).
    const float u = std::min((uPatch - pEnv) / (1 - pEnv), 0x1.fffffep-1f);
    EmitterSample s = emitters.sample(u, uPoint);
    if (!(s.pdfA > 0)) return std::nullopt;
    Vec3 local = cosineHemisphere(uDir);
    if (!(local.z > 0)) return std::nullopt;
    Vec3 d = Frame(s.n).toWorld(local);
    // Le cosθ / (pdfA · cosθ/π): the cosine cancels exactly [SK98 eq. 25].
    return EmitterRay{spawnRay(s.p, s.n, d), s.Le * (kPi / (s.pdfA * (1 - pEnv)))};
}

std::optional<ScatterRay> scatterFrom(const LightVertex& v, Rng& rng) {
    const float uLobe = rng.next1D();
    return scatterFrom(v, uLobe, rng.next2D());
}

std::optional<ScatterRay> scatterFrom(const LightVertex& v, float uLobe, Vec2 u) {
    std::optional<BsdfSample> bs = v.bsdf->sample(v.localArrive(), uLobe, u, TransportMode::Importance);
    if (!bs || !(bs->pdfW > 0) || bs->weight.isBlack()) return std::nullopt;
    Vec3 d = normalize(v.frame.toWorld(bs->wi));
    float corr = shadingCorrection(v, d);
    if (!(corr > 0)) return std::nullopt;
    return ScatterRay{spawnRay(v.p, v.ng, d), bs->weight * corr};
}

}  // namespace rb
