// Lambertian reflector f = ρ/π, two-sided.

#include "rb/bsdf/materials.h"
#include "rb/core/check.h"
#include "rb/sampling/warp.h"

#include <sstream>

namespace rb {
namespace {

class Lambert final : public Bsdf {
public:
    explicit Lambert(Rgb rho) : m_rho(rho), m_f(rho * kInvPi) {}

    Rgb eval(Vec3 wi, Vec3 wo, TransportMode) const override {
        // Two-sided: nonzero iff wi and wo lie on the same side of the surface.
        return wi.z * wo.z > 0 ? m_f : Rgb(0.0f);
    }

    float pdfW(Vec3 wi, Vec3 wo) const override {
        return wi.z * wo.z > 0 ? std::fabs(wi.z) * kInvPi : 0.0f;
    }

    std::optional<BsdfSample> sample(Vec3 wo, float uLobe, Vec2 u, TransportMode) const override {
        const std::optional<Vec3> wi = sampleDirection(wo, uLobe, u);
        // f|cos|/pdf = ρ exactly for cosine sampling.
        return wi ? std::optional<BsdfSample>(BsdfSample{*wi, m_rho, std::fabs(wi->z) * kInvPi}) : std::nullopt;
    }

    std::optional<Vec3> sampleDirection(Vec3 wo, float, Vec2 u) const override {
        if (wo.z == 0) return std::nullopt;
        Vec3 wi = cosineHemisphere(u);
        if (wi.z <= 0) return std::nullopt;  // measure-zero rim of the disk map
        wi.z = std::copysign(wi.z, wo.z);
        return wi;
    }

    Rgb albedo(Vec3) const override { return m_rho; }
    float maxAlbedo() const override { return m_rho.maxComponent(); }
    bool isDiffuse() const override { return true; }
    bool pointSymmetric() const override { return true; }

    std::string describe() const override {
        std::ostringstream os;
        os << "lambert reflectance=" << m_rho;
        return os.str();
    }

private:
    Rgb m_rho;
    Rgb m_f;
};

}  // namespace

std::unique_ptr<Bsdf> makeLambert(Rgb reflectance) {
    RB_CHECK(reflectance.r >= 0 && reflectance.g >= 0 && reflectance.b >= 0);
    RB_CHECK(reflectance.maxComponent() <= 1.0f);
    return std::make_unique<Lambert>(reflectance);
}

}  // namespace rb
