#include "rb/transport/bundle/semi_iteration.h"

#include "rb/core/check.h"
#include "rb/core/parameters.h"
#include "rb/transport/bundle/visibility_engine.h"

#include <tbb/parallel_for.h>

namespace rb {

bool allDiffuse(const PatchGeometry& geometry) {
    for (const BundleMaterial& m : geometry.materials)
        if (!m.diffuse) return false;
    return true;
}

void requireDiffuseForSemi(const Scene& scene) {
    for (const Material& m : scene.materials())
        if (!m.bsdf->isDiffuse())
            throw ParameterError("scheme", "semi-iteration needs a scene whose materials are all diffuse (only then "
                                           "is its complete radiance one value per patch side), but material \"" +
                                               m.name + "\" is not; use normal or dstep");
}

void semiIterate(const PatchGeometry& geometry, const PatchIncoming& incoming, Vec3 d, Vec3 dNext, float weight,
                 bool twoWay, const PatchRadiance* direct, float alpha, SideRadiance& average,
                 PatchRadiance& radiance) {
    const size_t n = geometry.size();
    RB_CHECK(average.front.size() == n && average.back.size() == n && allDiffuse(geometry));
    radiance.plus.resize(n);
    radiance.minus.resize(n);
    const float keep = 1 - alpha;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kPatchChunk), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            const Vec3 ng = geometry.normals[i];
            const BundleMaterial& m = geometry.materials[geometry.material[i]];
            // A side reflects the light arriving from its own hemisphere: ωi = +d
            // (twoWay only) or ωi = -d, whichever lies on that side. The light on
            // the other side belongs to the other side's estimate, which is what
            // keeps each side's L' unbiased in one-way transfer too.
            const float cosD = dot(ng, d);
            Rgb fromFront = cosD > 0 ? (twoWay ? incoming.plus[i] : Rgb()) : incoming.minus[i];
            Rgb fromBack = cosD > 0 ? incoming.minus[i] : (twoWay ? incoming.plus[i] : Rgb());
            if (cosD == 0) fromFront = fromBack = Rgb();  // grazing: f is zero across the plane
            Rgb front = m.transported + (weight * m.diffuseF) * fromFront;
            Rgb back = (weight * m.diffuseF) * fromBack;
            // D holds the direct light toward +d' and -d', which leave opposite sides.
            const bool plusIsFront = dot(ng, dNext) > 0;
            if (direct) {
                front += plusIsFront ? direct->plusOf(i) : direct->minusOf(i);
                back += plusIsFront ? direct->minusOf(i) : direct->plusOf(i);
            }
            average.front[i] = alpha * front + keep * average.front[i];
            average.back[i] = alpha * back + keep * average.back[i];
            if (plusIsFront)
                radiance.set(i, average.front[i], average.back[i]);
            else
                radiance.set(i, average.back[i], average.front[i]);
        }
    }, tbb::simple_partitioner());
}

}  // namespace rb
