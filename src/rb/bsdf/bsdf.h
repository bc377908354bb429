#pragma once
// BSDF interface.
//
// Conventions (read these before writing a BSDF or an integrator):
// - Every direction is a unit vector in the local shading frame (z = shading
//   normal) and points AWAY from the surface (docs/algorithms.md, Conventions; as pbrt and Mitsuba).
// - `wo` is the direction radiance leaves toward (the eye side of a path);
//   `wi` is the direction radiance arrives from (the light side). So the
//   rendering equation reads Lo(wo) = ∫ Li(wi) f(wi, wo) |cos θi| dwi.
// - eval() returns f without the cosine. Directions in the lower hemisphere
//   are valid: opaque BSDFs are two-sided (mirror-symmetric about the tangent
//   plane, zero when wi and wo lie on opposite sides); dielectrics transmit
//   between opposite sides.
// - sample() draws wi given wo; `weight` = f·|cos θi| / pdfW.
// - TransportMode::Importance is the adjoint used when tracing from lights:
//   only refraction differs (no 1/η² radiance compression) [Veach 1997, §5.2].

#include "rb/core/rgb.h"
#include "rb/core/vec.h"

#include <cmath>
#include <optional>
#include <span>
#include <string>

namespace rb {

enum class TransportMode { Radiance, Importance };

struct BsdfSample {
    Vec3 wi;      ///< sampled incident direction, local frame
    Rgb weight;   ///< f(wi, wo) |cos θi| / pdfW
    float pdfW;   ///< solid-angle density of wi
};

class Bsdf {
public:
    virtual ~Bsdf() = default;

    /// f(wi, wo) in 1/sr, no cosine.
    virtual Rgb eval(Vec3 wi, Vec3 wo, TransportMode mode = TransportMode::Radiance) const = 0;
    /// out[k] = eval(wi[k], wo[k]) for every k, to the bit; the spans have one
    /// size. A BSDF whose eval() is long may evaluate several pairs at once.
    virtual void evalMany(std::span<const Vec3> wi, std::span<const Vec3> wo, std::span<Rgb> out) const {
        for (size_t k = 0; k < out.size(); ++k) out[k] = eval(wi[k], wo[k]);
    }
    /// Solid-angle density with which sample(wo, ...) returns wi.
    virtual float pdfW(Vec3 wi, Vec3 wo) const = 0;
    /// Draws wi for a given wo. uLobe picks among lobes (reflect/refract,
    /// diffuse/specular). By default sampleDirection() and weigh().
    virtual std::optional<BsdfSample> sample(Vec3 wo, float uLobe, Vec2 u,
                                             TransportMode mode = TransportMode::Radiance) const {
        const std::optional<Vec3> wi = sampleDirection(wo, uLobe, u);
        return wi ? weigh(*wi, wo, mode) : std::nullopt;
    }
    /// The wi that sample() draws, before its weight: a caller that may drop
    /// the sample for where wi leads (the eye's BSDF rays that miss every
    /// shadow emitter) then pays for f and its density only where it keeps
    /// it, with weigh(). nullopt where no direction is drawn.
    virtual std::optional<Vec3> sampleDirection(Vec3 wo, float uLobe, Vec2 u) const = 0;
    /// sample()'s weight and density for a wi that sampleDirection() drew:
    /// f(wi, wo) |cos θi| / pdfW(wi, wo), nullopt where the density is 0.
    /// The same bits as sample() wherever that is not overridden (Lambert's
    /// gives f|cos|/pdf as ρ exactly).
    std::optional<BsdfSample> weigh(Vec3 wi, Vec3 wo, TransportMode mode = TransportMode::Radiance) const {
        const float pdf = pdfW(wi, wo);
        if (!(pdf > 0)) return std::nullopt;
        return BsdfSample{wi, eval(wi, wo, mode) * (std::fabs(wi.z) / pdf), pdf};
    }
    /// Directional albedo a(wo) = ∫ f(wi, wo) |cos θi| dwi, per channel, ≤ 1.
    /// For transmitting BSDFs f is the Importance-mode one here: a(wo) is the
    /// fraction of the power arriving from wo that is scattered (the
    /// Radiance-mode integral exceeds 1 inside a denser medium).
    virtual Rgb albedo(Vec3 wo) const = 0;
    /// Largest albedo over all wo and channels (the contraction bound λ of SK98 §2).
    virtual float maxAlbedo() const = 0;
    /// True if light passes to the other side (dielectrics).
    virtual bool transmits() const { return false; }
    /// True for purely Lambertian surfaces: the bundle method's semi-iteration needs it.
    virtual bool isDiffuse() const { return false; }
    /// True if f(-wi, -wo) = f(wi, wo) for all directions, to the bit: an
    /// isotropic BSDF that is the same on both sides. The bundle method's
    /// reflection then evaluates f once for the two sides of a patch.
    virtual bool pointSymmetric() const { return false; }
    /// One line: type and parameters, for logs and `raybundle info`.
    virtual std::string describe() const = 0;
};

}  // namespace rb
