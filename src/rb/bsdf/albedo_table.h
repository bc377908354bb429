#pragma once
// Directional albedo a(wo) tabulated over |cos θo| for isotropic BSDFs whose
// albedo has no closed form. Built once at construction by deterministic
// quadrature; looked up by linear interpolation.

#include "rb/core/rgb.h"
#include "rb/core/vec.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <functional>

namespace rb {

class AlbedoTable {
public:
    /// Nodes at |cos θo| = x³, x = i/(kSize-1): dense near grazing, where the
    /// albedo of a smooth microfacet lobe falls steeply once tan θo ~ 1/alpha
    /// (down to cos θo ~ 1e-3 for the smallest alpha).
    /// The node at 0 is evaluated at kMinCos. Accuracy: albedo_table_test.cpp,
    /// energy_test.cpp.
    static constexpr int kSize = 64;
    static constexpr float kMinCos = 1e-6f;

    AlbedoTable() = default;
    /// Fills the table with albedoAt(cosθo), cosθo in (0, 1].
    explicit AlbedoTable(const std::function<Rgb(float)>& albedoAt);

    /// Interpolated albedo at |cos θo| = absCos in [0, 1].
    Rgb lookup(float absCos) const {
        float x = std::cbrt(std::min(absCos, 1.0f)) * float(kSize - 1);
        int i = std::min(int(x), kSize - 2);
        float t = x - float(i);
        return m_values[i] * (1.0f - t) + m_values[i + 1] * t;
    }
    /// Largest tabulated value over nodes and channels (interpolation never exceeds it).
    float maxValue() const { return m_max; }

private:
    std::array<Rgb, kSize> m_values{};
    float m_max = 0;
};

/// Deterministic quadrature over the GGX visible-normal sample square [0,1)²
/// (Ggx::sampleVisible) of a bounded integrand, e.g. a sampling weight.
/// Azimuth u.y: midpoint rule (periodic). Radius² u.x: cells graded for alpha,
/// with boundaries u_k = ½ k/K + ½ U(θ_k), U(θ) = tan²θ/(α² + tan²θ), θ_k =
/// (π/2) k/K, exact cell weights and midpoint evaluation. U is the u.x at which
/// a normal-incidence sample tilts by θ, so half the cells resolve the thin rim
/// u.x → 1 (microfacets tilted past ~45°, where wi crosses the horizon), which
/// a uniform grid misses for small alpha.
/// Resolution used for the microfacet albedo tables (per table node): error
/// < 0.2% against 512×64 for gold, alpha 0.001 to 1; 32 azimuth cells gave
/// the same, 32 radial cells up to 0.4%.
inline constexpr int kVndfRadialCells = 64, kVndfAzimuthCells = 16;

Rgb integrateVndfSquare(int resRadial, int resAzimuth, float alpha, const std::function<Rgb(Vec2)>& f);

}  // namespace rb
