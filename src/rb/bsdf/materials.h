#pragma once
// The four BSDFs of the foundation. Constructors take validated parameters;
// range checks against user input happen in the scene parser, which knows the
// file location (RB_CHECK here only guards our own code).

#include "rb/bsdf/bsdf.h"

#include <memory>
#include <string>
#include <vector>

namespace rb {

/// Lambert: f = ρ/π.
std::unique_ptr<Bsdf> makeLambert(Rgb reflectance);

/// Energy-normalized Phong: f = kd/π + ks (n+2)/(2π) cos^n α, α the angle between
/// wi and the mirror direction of wo. Requires kd + ks ≤ 1 per channel, which
/// bounds the albedo by 1 [Lafortune & Willems 1994].
std::unique_ptr<Bsdf> makePhong(Rgb kd, Rgb ks, float exponent);

/// Conductor: GGX microfacet lobe with the exact conductor Fresnel term for a
/// complex index eta + i k (per RGB channel). roughness is the GGX alpha,
/// clamped to ≥ 1e-3 (kMinAlpha): the bundle method needs a finite eval().
std::unique_ptr<Bsdf> makeRoughConductor(Rgb eta, Rgb k, float roughness);

/// Complex index of refraction presets for metals: linear-RGB projections of
/// measured spectra (sources in conductor_presets.cpp).
struct ConductorPreset {
    std::string name;
    Rgb eta, k;
};
/// gold, silver, copper (and aluminium). Empty optional for unknown names.
std::optional<ConductorPreset> conductorPreset(const std::string& name);
std::vector<std::string> conductorPresetNames();

/// Rough dielectric (GGX) with reflection and refraction [Walter et al. 2007].
/// ior is interior/exterior; the exterior is the side the shading normal points to.
/// tint multiplies transmission only. roughness is clamped like the conductor's.
/// Requires |ior - 1| > 1e-4: at ior = 1 refraction is a delta, which eval() cannot hold.
std::unique_ptr<Bsdf> makeRoughDielectric(float ior, float roughness, Rgb tint = Rgb(1.0f));

}  // namespace rb
