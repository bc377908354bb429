#include "rb/scene/emitters.h"

#include "rb/core/check.h"
#include "rb/core/math.h"
#include "rb/sampling/warp.h"
#include "rb/scene/scene.h"

#include <cmath>
#include <algorithm>

namespace rb {

EmitterSampler::EmitterSampler(const std::vector<Patch>& patches, const std::vector<Material>& materials)
    : m_pdfAByPatch(patches.size(), 0.0f) {
    // Power of a one-sided Lambertian emitter: Φ = ∫∫ Le cosθ dω dA = π Le A.
    std::vector<double> weight;
    std::vector<double> area;
    double power[3] = {0, 0, 0};
    for (uint32_t i = 0; i < patches.size(); ++i) {
        const Patch& p = patches[i];
        RB_CHECK(p.material < materials.size());
        const Rgb le = materials[p.material].emission;
        if (le.isBlack() || !(p.area > 0)) continue;
        m_patches.push_back(i);
        m_geometry.push_back(p);
        m_Le.push_back(le);
        const Rgb phi = le * (kPi * p.area);
        for (int c = 0; c < 3; ++c) power[c] += double(kPi) * double(le[c]) * double(p.area);
        weight.push_back(double(phi.luminance()));
        area.push_back(double(p.area));
    }
    m_totalPower = Rgb(float(power[0]), float(power[1]), float(power[2]));
    if (m_patches.empty()) return;

    // Choose patches ∝ luminance of their power; should that vanish while some
    // power does not (a colour with zero luminance weight), fall back to area.
    double total = 0;
    for (double w : weight) total += w;
    if (!(total > 0)) {
        weight = area;
        total = 0;
        for (double w : weight) total += w;
    }
    RB_CHECK(total > 0);
    m_cdf.resize(m_patches.size());
    double run = 0;
    for (size_t j = 0; j < m_patches.size(); ++j) {
        run += weight[j];
        m_cdf[j] = float(run / total);
    }
    m_cdf.back() = 1.0f;
    // Take each patch's probability from the stored float CDF, so sample() and
    // pdfA() agree exactly on what sample() actually does.
    float prev = 0;
    for (size_t j = 0; j < m_patches.size(); ++j) {
        const float prob = m_cdf[j] - prev;
        prev = m_cdf[j];
        m_pdfAByPatch[m_patches[j]] = prob / m_geometry[j].area;
    }
}

EmitterSample EmitterSampler::sample(float u1, Vec2 u2) const {
    RB_CHECK(!m_patches.empty());
    // First entry with cdf > u1; skips zero-probability entries since cdf[j-1] <= u1.
    size_t j = size_t(std::upper_bound(m_cdf.begin(), m_cdf.end(), u1) - m_cdf.begin());
    j = std::min(j, m_patches.size() - 1);
    const Patch& p = m_geometry[j];
    EmitterSample s;
    s.patch = m_patches[j];
    s.p = p.point(uniformTriangle(u2));
    s.n = p.ng;
    s.Le = m_Le[j];
    s.pdfA = m_pdfAByPatch[s.patch];
    return s;
}

float EmitterSampler::pdfA(uint32_t patch) const {
    return patch < m_pdfAByPatch.size() ? m_pdfAByPatch[patch] : 0.0f;
}

EmitterConnection connectToEmitter(const EmitterSampler& sampler, Vec3 p, float uPatch, Vec2 uPoint) {
    EmitterConnection c;
    c.sample = sampler.sample(uPatch, uPoint);
    Vec3 toLight = c.sample.p - p;
    c.dist2 = lengthSquared(toLight);
    if (!(c.dist2 > 0) || !(c.sample.pdfA > 0)) return c;
    c.wi = toLight / std::sqrt(c.dist2);
    // One-sided emitters: only the front (geometric-normal) side emits.
    float cosLight = -dot(c.wi, c.sample.n);
    if (cosLight <= 0) return c;
    c.Le = c.sample.Le;
    // Area density to solid angle: pdfW = pdfA · d² / cos θ_light.
    c.pdfW = c.sample.pdfA * c.dist2 / cosLight;
    return c;
}

}  // namespace rb
