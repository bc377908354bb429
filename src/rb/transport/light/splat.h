#pragma once
// Splatting a power-carrying vertex into the pinhole camera (the measurement
// M of T*L, SK98 §4 "tracing a ray from the eye to this point").

#include "rb/transport/light/light_vertex.h"

#include <cstdint>
#include <optional>

namespace rb {

/// Contribution of one vertex to one pixel, in pixel radiance (the pixel's
/// average radiance over its footprint, the unit of the final image).
struct Splat {
    uint32_t pixel = 0;   ///< y * width + x
    Rgb value;
};

/// Light leaving v toward the pinhole, if the pinhole sees v.
///
/// Derivation. After T*, the radiance leaving x is L(x,ω) = Φ δ_A(x - x_n) f(ω_n → ω)
/// (SK98 eq. 24; the δ is over area, the arrival cosine is already inside Φ, eq. 26-28).
/// The camera measures I_j = ∫_A We(ω_c) L(x→c) G(x,c) V dA with G = |cos θ_x| cos θ_c / d²
/// and We = 1/(A_pixel cos⁴θ_c) (Camera::importance), normalised so that
/// ∫_pixel We cos θ_c dω = 1, i.e. I_j is the average radiance over pixel j.
/// The δ collapses the integral:
///     I_j = Φ · f(ω_n → ω_eye) · |cos θ_x| · cos θ_c · We / d² · V(x, c)
///         = Φ · f · |cos θ_x| / (A_pixel cos³θ_c d²) · V,
/// added to the single pixel j that x projects to. With shading normals the
/// adjoint correction turns f |ω_eye·ns| into f |ω_n·ns| |ω_eye·ng| / |ω_n·ng|
/// (Veach 1997 §5.3). Checked by the furnace test (L = Le/(1-ρ)).
std::optional<Splat> splatToEye(const Scene& scene, const LightVertex& v);

}  // namespace rb
