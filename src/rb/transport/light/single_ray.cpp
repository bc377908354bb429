#include "rb/transport/light/single_ray.h"

#include <algorithm>
#include <cstdint>

namespace rb {

SingleRayChain::SingleRayChain(const Scene& scene, uint64_t seed, uint64_t stream, int walkLength)
    : m_scene(&scene), m_rng(seed, stream), m_walkLength(std::max(1, walkLength)),
      m_emittedLum(sourcePower(scene).luminance()) {}

SingleRayChain::SingleRayChain(const Scene& scene, std::unique_ptr<PointSequence> points, int walkLength)
    : m_scene(&scene), m_rng(0, 0), m_points(std::move(points)), m_walkLength(std::max(1, walkLength)),
      m_emittedLum(sourcePower(scene).luminance()) {}

void SingleRayChain::saveState(StateWriter& out) const {
    if (m_points) out.state("points", *m_points);
    else out.state("rng", m_rng);
    out.value("walk-length", m_walkLength);
    out.value("steps", m_steps);
    out.value("estimating", m_estimating);
    out.value("has-point", m_point.has_value());
    if (m_point) {
        auto section = out.section("point");
        m_point->saveState(out);
    }
    out.state("stats", m_stats);
}

void SingleRayChain::loadState(StateReader& in) {
    if (m_points) in.state("points", *m_points);
    else in.state("rng", m_rng);
    if (in.value<int64_t>("walk-length") != m_walkLength) in.fail("walk-length", "differs from this run's");
    m_steps = in.value<int64_t>("steps");
    if (m_steps < 0) in.fail("steps", "is negative");
    m_estimating = in.flag("estimating");
    m_point.reset();
    if (in.flag("has-point")) {
        auto section = in.section("point");
        m_point.emplace().loadState(in, *m_scene);
    }
    in.state("stats", m_stats);
}

std::optional<Splat> SingleRayChain::step() {
    if (!(m_emittedLum > 0)) return std::nullopt;  // nothing emits: L = 0 beyond M·Le
    const bool walkStart = atWalkStart();
    ++m_steps;

    // Φ_{n+1} = Φe + Φ_n ⊙ a(x_n, ω_n) and q = lum Φe / lum Φ_{n+1} [SK98 §4; header].
    Rgb continued;
    if (m_point) continued = m_point->power * m_point->bsdf->albedo(m_point->localArrive());
    float continuedLum = std::max(continued.luminance(), 0.0f);
    float totalLum = m_emittedLum + continuedLum;
    float q = m_emittedLum / totalLum;

    // The randomization point: drawn whole from the sequence, or value by value
    // from the Rng in the order of use (only what the step needs).
    float u[kPointDimensions];
    if (m_points) m_points->next(u);
    auto draw1 = [&](size_t k) { return m_points ? u[k] : m_rng.next1D(); };
    auto draw2 = [&](size_t k) { return m_points ? Vec2{u[k], u[k + 1]} : m_rng.next2D(); };

    std::optional<Ray> ray;
    Rgb power;
    if (!walkStart) {
        // Inside a D-step walk: no emission; the point's power goes on, or, if
        // its light has left the scene, nothing is carried until the next walk.
        if (!m_point) return std::nullopt;
        const float uLobe = draw1(1);
        if (std::optional<ScatterRay> s = scatterFrom(*m_point, uLobe, draw2(4))) {
            ray = s->ray;
            power = m_point->power * s->weight;
        }
    } else if (!m_point || continuedLum <= 0 || draw1(0) < q) {
        ++m_stats.walks;
        const float uPatch = draw1(1);
        const Vec2 uPoint = draw2(2);
        if (std::optional<EmitterRay> e = sampleEmitterRay(*m_scene, uPatch, uPoint, draw2(4))) {
            ray = e->ray;
            power = e->weight / q;
        }
    } else if (std::optional<ScatterRay> s = [&] {
                   const float uLobe = draw1(1);
                   return scatterFrom(*m_point, uLobe, draw2(4));
               }()) {
        ray = s->ray;
        // Point branch: Φ_n (f cos/pdf) c_s / (1-q), with 1-q = lum(Φ_n a)/lum Φ_{n+1}.
        power = m_point->power * s->weight * (totalLum / continuedLum);
    }
    m_point.reset();
    if (!ray) return std::nullopt;  // a zero-weight sample: no point receives power

    ++m_stats.rays;
    std::optional<Hit> hit = m_scene->rays().intersect(*ray);
    if (!hit) return std::nullopt;  // the ray left the scene: no point [SK98 §4]
    m_point = makeLightVertex(*m_scene, *ray, *hit, power);
    m_stats.maxCarriedLuminance = std::max(m_stats.maxCarriedLuminance, double(power.luminance()));

    ++m_stats.eyeConnections;
    std::optional<Splat> splat = splatToEye(*m_scene, *m_point);
    if (splat) ++m_stats.splats;
    return splat;
}

}  // namespace rb
