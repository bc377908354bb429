#include "rb/transport/light/light_path.h"

#include <algorithm>

namespace rb {

LightPathChain::LightPathChain(const Scene& scene, uint64_t seed, uint64_t stream)
    : m_scene(&scene), m_rng(seed, stream) {}

void LightPathChain::walk(std::vector<Splat>& splats) {
    ++m_stats.walks;
    std::optional<EmitterRay> e = sampleEmitterRay(*m_scene, m_rng);
    if (!e) return;
    Ray ray = e->ray;
    Rgb power = e->weight;
    for (int bounce = 0; bounce < kMaxBounces; ++bounce) {
        ++m_stats.rays;
        std::optional<Hit> hit = m_scene->rays().intersect(ray);
        if (!hit) return;
        LightVertex v = makeLightVertex(*m_scene, ray, *hit, power);
        m_stats.maxCarriedLuminance = std::max(m_stats.maxCarriedLuminance, double(power.luminance()));
        ++m_stats.eyeConnections;
        if (std::optional<Splat> s = splatToEye(*m_scene, v)) {
            splats.push_back(*s);
            ++m_stats.splats;
        }

        // Russian roulette on the expected power after the bounce.
        float lum = power.luminance();
        if (!(lum > 0)) return;
        float survive = std::min(1.0f, (power * v.bsdf->albedo(v.localArrive())).luminance() / lum);
        if (!(survive > 0) || m_rng.next1D() >= survive) return;
        std::optional<ScatterRay> s = scatterFrom(v, m_rng);
        if (!s) return;
        power = power * s->weight / survive;
        ray = s->ray;
    }
}

}  // namespace rb
