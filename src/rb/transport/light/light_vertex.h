#pragma once
// Building blocks shared by both light methods: a surface point that received
// power, emitter rays, adjoint BSDF sampling with the shading-normal correction.
//
// Conventions (bsdf.h, pbrt's for light paths): at a light vertex the argument
// `wo` of Bsdf::eval/sample is the direction TOWARD THE PREVIOUS VERTEX (where the
// power came from) and `wi` the direction the power leaves in; the mode is
// TransportMode::Importance, the adjoint [Veach 1997 §3.7, §5.2].

#include "rb/core/frame.h"
#include "rb/core/rgb.h"
#include "rb/geometry/camera.h"
#include "rb/geometry/ray_caster.h"
#include "rb/sampling/rng.h"
#include "rb/scene/scene.h"

#include <cstdint>
#include <optional>

namespace rb {

/// A point x_n that received power Φ_n from direction ω_n (SK98 §4).
struct LightVertex {
    uint32_t patch = 0;
    Vec3 p;              ///< position
    Vec3 ng;             ///< geometric normal of the patch
    Vec3 ns;             ///< shading normal (== ng exactly on flat patches)
    Frame frame;         ///< shading frame around ns
    const Bsdf* bsdf = nullptr;
    Vec3 wArrive;        ///< unit, world, points back to where the power came from
    Rgb power;           ///< Φ_n, RGB, in scene power units
    bool flat = true;    ///< ns == ng: the shading-normal correction is exactly 1

    Vec3 localArrive() const { return frame.toLocal(wArrive); }

    /// Every member; loading takes the BSDF from the patch's material in
    /// `scene` and refuses a patch the scene does not have.
    void saveState(StateWriter& out) const;
    void loadState(StateReader& in, const Scene& scene);
};

/// The vertex a ray hit; `power` is what it carries there.
LightVertex makeLightVertex(const Scene& scene, const Ray& ray, const Hit& hit, Rgb power);

/// Veach's adjoint correction for shading normals (Veach 1997 eq. 5.19; pbrt-v3
/// CorrectShadingNormal): a particle scattered from wArrive into wNext gets
/// |wArrive·ns| |wNext·ng| / (|wArrive·ng| |wNext·ns|). 1 on flat patches; 0 when
/// a denominator vanishes (grazing at float precision: zero-measure, dropped).
float shadingCorrection(const LightVertex& v, Vec3 wNext);

/// The power the environment sends into the scene, as the light methods emit it:
/// uniform directions t and, for each, uniform points on the disk of radius R
/// (the scene's bounding sphere, slightly enlarged) perpendicular to t, outside
/// the scene: Φ_env = Le_env · 4π · πR². Rays that miss the scene carry their
/// share away unused, so the estimate stays unbiased. Black when Le_env is.
Rgb environmentPower(const Scene& scene);
/// Φe of the light methods: the emitting patches' power plus environmentPower().
Rgb sourcePower(const Scene& scene);

/// A ray leaving a light source, and its power weight: π Le / pdfA for a patch
/// (Le cosθ / (pdfA pdfW)), Φ_env for the environment, each divided by the
/// probability of choosing that source.
struct EmitterRay {
    Ray ray;
    Rgb weight;
};
/// The source by luminance power (the environment, or the patches), then for a
/// patch: which one ∝ its power, a uniform point on it, a cosine-weighted
/// direction about the emitting side; for the environment: a uniform direction
/// and a uniform point on its disk. uPatch chooses (reused after the source
/// choice), uPoint places, uDir points. Empty when nothing emits.
std::optional<EmitterRay> sampleEmitterRay(const Scene& scene, float uPatch, Vec2 uPoint, Vec2 uDir);
/// The same with the numbers drawn from rng in that order.
std::optional<EmitterRay> sampleEmitterRay(const Scene& scene, Rng& rng);

/// A scattered particle: the ray and the factor its power is multiplied by,
/// f cosθ / pdf times the shading-normal correction.
struct ScatterRay {
    Ray ray;
    Rgb weight;
};
/// Samples the next direction at v with Bsdf::sample(..., Importance) from the
/// random numbers uLobe and u.
std::optional<ScatterRay> scatterFrom(const LightVertex& v, float uLobe, Vec2 u);
/// The same with the numbers drawn from rng in that order.
std::optional<ScatterRay> scatterFrom(const LightVertex& v, Rng& rng);

}  // namespace rb
