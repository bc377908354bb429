#pragma once
// Helpers shared by the bundle module's statistical tests.

#include "rb/scene/builder.h"
#include "rb/scene/builtin/builtin_scenes.h"
#include "rb/scene/builtin/scene_kit.h"
#include "rb/scene/loader.h"
#include "rb/testing/centre_view.h"
#include "rb/transport/bundle/bundle_iteration.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace rb::test {

/// A built-in scene ("cornell", "cornell-glossy") with every material
/// emitting Le = 0.1, its light's own emission replaced: every direction then
/// finds light, where the Cornell light (≈0.05 sr from the floor) is found
/// by few, so the bundles' estimates of the same geometry, tessellation and
/// materials have a small part of the noise (cornell_test.cpp).
inline std::unique_ptr<Scene> glowingBox(const std::string& builtin, const LoadOptions& options) {
    SceneDesc d = *builtinSceneDesc(builtin);
    for (MaterialDesc& m : d.materials) m.emission = Rgb(0.1f);
    d.name = "glowing " + builtin;
    return buildScene(d, options);
}

/// A two-sided white panel (object 0) between a red lamp before it and a blue
/// one behind (objects 2 and 3), and a gold plate below (object 1) that both
/// light: the diffuse patches receive shadow-ray light on both sides, and the
/// glossy ones from emitters of different Le (DirectAverage's second sums and
/// lastEmission). About `patches` patches, size² pixels.
inline std::unique_ptr<Scene> litOnBothSides(int patches = 400, int size = 8) {
    using namespace kit;
    SceneDesc d;
    d.name = "lit on both sides";
    const uint32_t white = lambert(d, "white", Rgb(0.7f));
    const uint32_t gold = conductor(d, "gold", "gold", 0.3f);
    const uint32_t red = lambert(d, "red", Rgb(0.5f), Rgb(4, 1, 1));
    const uint32_t blue = lambert(d, "blue", Rgb(0.5f), Rgb(1, 1, 4));
    const Vec3 x(1, 0, 0);
    // Unit quads span [-1, 1]²: a 2×2 panel, a 2×2 plate below it, 0.5×0.5 lamps.
    addQuad(d, white, "panel", place({0, 0, 0}, {1, 1, 1}));
    addQuad(d, gold, "plate", place({0, -1.2f, 0}, {1, 1, 1}, x, -90));
    addQuad(d, red, "front_lamp", place({0, 0, 1.5f}, {0.25f, 0.25f, 1}, x, 180));
    addQuad(d, blue, "back_lamp", place({0, 0, -1.5f}, {0.25f, 0.25f, 1}));
    CameraDesc c;
    c.position = {3, 1, 4};
    c.lookAt = {0, 0, 0};
    c.up = {0, 1, 0};
    c.vfovDegrees = 50;
    c.width = c.height = size;
    d.camera = c;
    LoadOptions lo;
    lo.width = lo.height = size;
    lo.targetPatches = patches;
    return buildScene(d, lo);
}

/// The built-in furnace (L = Le/(1-ρ)) seen from its centre by a 150° camera
/// of size² pixels. For one direction d every patch's incoming light is
/// weighted by its own 2|cos θ|; a wide view averages the eye estimate over
/// patches of many orientations, where a narrow one sees a few of about the
/// same, so the image's noise is lower (about half the variance of the
/// built-in 60° view at ρ = 0.5).
inline std::unique_ptr<Scene> wideFurnace(double rho, double le, int size = 12) {
    LoadOptions lo;
    lo.width = lo.height = size;
    auto scene = loadScene("furnace:albedo=" + std::to_string(rho) + ",emission=" + std::to_string(le), lo);
    scene->setCamera(centreView(*scene, 150.0f, size));
    return scene;
}

/// Batch means of the image estimate over iterations. Iterations of one chain
/// are correlated (L_n depends on L_{n-1}, with lag-k correlation ≈ ρ^k), so the
/// per-iteration spread would underestimate the error of the mean. Batches of
/// length ≫ 1/(1-ρ) are nearly independent, and the spread of their means gives
/// an honest standard error [standard MCMC batch means].
struct BatchMeans {
    std::vector<Film> batches;   ///< the mean image of each batch
    /// Each batch's mean of leavingRadiance(): what the transfer itself made,
    /// before any eye estimate.
    std::vector<double> leaving;
    double mean(size_t pixel, int channel) const {
        double s = 0;
        for (const Film& f : batches) s += double(f[pixel][channel]);
        return s / double(batches.size());
    }
    double standardError(size_t pixel, int channel) const {
        double m = mean(pixel, channel), s2 = 0;
        for (const Film& f : batches) s2 += (double(f[pixel][channel]) - m) * (double(f[pixel][channel]) - m);
        double b = double(batches.size());
        return std::sqrt(s2 / (b - 1) / b);
    }
    /// The same for the mean over all pixels of channel c.
    void imageMean(int channel, double& mean, double& standardError) const {
        std::vector<double> m;
        for (const Film& f : batches) {
            double s = 0;
            for (size_t p = 0; p < f.size(); ++p) s += double(f[p][channel]);
            m.push_back(s / double(f.size()));
        }
        mean = 0;
        for (double x : m) mean += x;
        mean /= double(m.size());
        double s2 = 0;
        for (double x : m) s2 += (x - mean) * (x - mean);
        standardError = std::sqrt(s2 / double(m.size() - 1) / double(m.size()));
    }
};

/// The radiance the patches send on, area-weighted over all of them (channel
/// average): L_i on the front side of each patch, along ±d' two-way (the back
/// side sends nothing in a closed scene) and along +d' one-way, which half of
/// a centrally symmetric tessellation faces (hence the 2). Over a whole closed
/// sphere the direction's randomness cancels (the patches' |cos θ| average to
/// 1/2 for every d), so in the furnace this mean has far less noise than an
/// image, which sees a few patches of similar orientation.
inline double leavingRadiance(const BundleIteration& it) {
    const PatchRadiance& L = it.radiance();
    const PatchGeometry& g = it.geometry();
    double sum = 0, area = 0;
    for (size_t i = 0; i < g.size(); ++i) {
        const double a = 1.0 / double(g.invArea[i]);
        sum += a * double((L.plusOf(i) + L.minusOf(i)).average());
        area += a;
    }
    return (it.options().twoWay ? 1.0 : 2.0) * sum / area;
}

/// Runs `burnIn` iterations unaveraged, then `batches` batches of `length`.
inline BatchMeans runBatches(BundleIteration& it, int burnIn, int batches, int length) {
    for (int i = 0; i < burnIn; ++i) it.step(false);
    BatchMeans out;
    // Each part of the image (bundle, eye direct, gather correction, final
    // gather) is averaged over the batch's estimates of that part, with its
    // weight in the limit (BundleIteration::limitWeights()).
    // A batch's own sums are the accumulators' growth over it.
    std::vector<ImageSum> previous;
    for (const ImageSum* part : it.imageSums()) previous.push_back(*part);
    for (int b = 0; b < batches; ++b) {
        double leaving = 0;
        for (int i = 0; i < length; ++i) {
            it.step(true);
            leaving += leavingRadiance(it) / length;
        }
        out.leaving.push_back(leaving);
        const auto parts = it.imageSums();
        std::vector<ImageSum> batch(parts.size());
        std::vector<WeightedSum> weighted;
        for (size_t k = 0; k < parts.size(); ++k) {
            batch[k] = *parts[k];
            for (size_t i = 0; i < batch[k].sums.size(); ++i) batch[k].sums[i] -= previous[k].sums[i];
            batch[k].count -= previous[k].count;
            previous[k] = *parts[k];
        }
        const std::vector<double> limit = it.limitWeights();
        for (size_t k = 0; k < batch.size(); ++k)
            weighted.push_back({&batch[k], batch[k].count > 0 ? limit[k] / double(batch[k].count) : 0.0});
        out.batches.push_back(weightedImage(it.imageWidth(), it.imageHeight(), weighted));
    }
    return out;
}

/// An independent chain: `burnIn` iterations unestimated, then on until
/// `estimated` estimates are in (D-step defers its first estimate to a walk
/// start); returns the image.
inline Film runChain(const Scene& scene, const BundleOptions& options, uint64_t seed, int burnIn, int estimated) {
    RenderSettings settings;
    settings.seed = seed;
    BundleIteration it(scene, settings, options);
    for (int i = 0; i < burnIn; ++i) it.step(false);
    while (it.estimates() < estimated) it.step(true);
    return it.image();
}

/// Object of each pixel when all of its corner and centre rays hit the same
/// object (edge pixels mix walls and are left out of the per-wall means).
inline std::vector<int> pixelObjects(const Scene& scene) {
    const Camera& cam = scene.camera();
    std::vector<int> obj(size_t(cam.width()) * size_t(cam.height()), -1);
    const Vec2 offsets[5] = {{0.5f, 0.5f}, {0.02f, 0.02f}, {0.98f, 0.02f}, {0.02f, 0.98f}, {0.98f, 0.98f}};
    for (int y = 0; y < cam.height(); ++y)
        for (int x = 0; x < cam.width(); ++x) {
            int o = -2;
            for (Vec2 off : offsets) {
                auto hit = scene.rays().intersect(cam.generateRay({float(x) + off.x, float(y) + off.y}));
                int here = hit ? int(scene.patch(hit->patch).object) : -1;
                if (o == -2) o = here;
                else if (o != here) o = -1;
            }
            obj[size_t(y) * size_t(cam.width()) + size_t(x)] = o;
        }
    return obj;
}

/// Block index of each pixel for square blocks of `size` pixels, row by row
/// from the top; a mask in the form pixelObjects() gives, for wallStats().
inline std::vector<int> pixelBlocks(int width, int height, int size) {
    std::vector<int> block(size_t(width) * size_t(height));
    const int across = (width + size - 1) / size;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) block[size_t(y) * size_t(width) + size_t(x)] = (y / size) * across + x / size;
    return block;
}

inline Film average(const std::vector<Film>& films, size_t from, size_t to) {
    Film out(films[0].width(), films[0].height());
    for (size_t p = 0; p < out.size(); ++p) {
        Rgb s;
        for (size_t k = from; k < to; ++k) s += films[k][p];
        out[p] = s / float(to - from);
    }
    return out;
}

/// Mean of a wall's whole pixels over several independent chains.
struct WallStats {
    double mean = 0, standardError = 0;
};
/// Mean of the channel averages over the pixels whose object is `object` (0 if none).
inline double wallMean(const Film& f, const std::vector<int>& obj, int object) {
    double s = 0;
    int n = 0;
    for (size_t p = 0; p < obj.size(); ++p)
        if (obj[p] == object) s += double(f[p].average()), ++n;
    return s / std::max(1, n);
}

/// Mean over a wall's pixels, and its standard error from the spread of the chains.
inline WallStats wallStats(const std::vector<Film>& chains, const std::vector<int>& obj, int object) {
    std::vector<double> m;
    for (const Film& f : chains) m.push_back(wallMean(f, obj, object));
    WallStats w;
    for (double x : m) w.mean += x / double(m.size());
    double s2 = 0;
    for (double x : m) s2 += (x - w.mean) * (x - w.mean);
    w.standardError = std::sqrt(s2 / double(m.size() - 1) / double(m.size()));
    return w;
}

}  // namespace rb::test
