#include "rb/scene/builtin/terrain.h"

#include "rb/core/check.h"
#include "rb/core/math.h"
#include "rb/sampling/rng.h"
#include "rb/scene/shapes.h"

#include <cmath>

namespace rb {

namespace {

// Grid of (n+1)² vertices over [-size/2, size/2]², two triangles per cell,
// counter-clockwise seen from +y.
MeshDesc gridMesh(int n, float size, uint32_t material) {
    MeshDesc m;
    const float h = size / float(n);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.positions.emplace_back(-0.5f * size + h * float(i), 0.0f, -0.5f * size + h * float(j));
    const auto at = [n](int i, int j) { return uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            // (i,j) -> (i,j+1) -> (i+1,j+1) is counter-clockwise seen from +y (z grows toward the viewer).
            m.faces.push_back({{at(i, j), at(i, j + 1), at(i + 1, j + 1)}, {}, material});
            m.faces.push_back({{at(i, j), at(i + 1, j + 1), at(i + 1, j)}, {}, material});
        }
    return m;
}

// Four travelling-wave components: direction (degrees), wavelength, relative
// amplitude, phase; wavelengths ≥ 6 cells of the default 140 m, 116-cell water grid.
struct Wave {
    float angle, wavelength, amplitude, phase;
};
constexpr Wave kWaves[] = {{20, 17, 1.0f, 0.0f}, {75, 11, 0.6f, 1.3f}, {-40, 7.3f, 0.35f, 2.1f}, {140, 23, 0.5f, 4.0f}};

}  // namespace

std::vector<float> diamondSquare(const TerrainParams& p) {
    RB_CHECK(p.level >= 1 && p.level <= 12);
    const int n = 1 << p.level, w = n + 1;
    std::vector<float> h(size_t(w) * size_t(w), 0.0f);
    const auto H = [&](int i, int j) -> float& { return h[size_t(j) * size_t(w) + size_t(i)]; };
    Rng rng(p.seed, 0);
    const auto offset = [&](float amp) { return amp * (2 * rng.next1D() - 1); };
    float amp = p.height;
    // The corners stay 0: the island term decides the coast, not four random numbers.
    for (int step = n; step > 1; step /= 2, amp *= p.roughness) {
        const int half = step / 2;
        // Diamond step: centre of each square = mean of its corners + noise.
        for (int j = half; j < n; j += step)
            for (int i = half; i < n; i += step)
                H(i, j) = 0.25f * (H(i - half, j - half) + H(i + half, j - half) + H(i - half, j + half) + H(i + half, j + half)) +
                          offset(amp);
        // Square step: edge midpoints = mean of the (up to four) neighbours + noise.
        for (int j = 0; j <= n; j += half)
            for (int i = (j / half) % 2 == 0 ? half : 0; i <= n; i += step) {
                float sum = 0;
                int cnt = 0;
                if (i >= half) sum += H(i - half, j), ++cnt;
                if (i + half <= n) sum += H(i + half, j), ++cnt;
                if (j >= half) sum += H(i, j - half), ++cnt;
                if (j + half <= n) sum += H(i, j + half), ++cnt;
                H(i, j) = sum / float(cnt) + offset(amp);
            }
    }
    if (p.island != 0)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const float x = 2 * float(i) / float(n) - 1, z = 2 * float(j) / float(n) - 1;
                H(i, j) += p.height * p.island * (1 - 4 * (x * x + z * z));
            }
    return h;
}

MeshDesc makeTerrain(const TerrainParams& p) {
    RB_CHECK(!p.bands.empty());
    const std::vector<float> h = diamondSquare(p);
    const int n = 1 << p.level;
    MeshDesc m = gridMesh(n, p.size, p.bands.front().second);
    m.name = "terrain";
    for (size_t v = 0; v < m.positions.size(); ++v) m.positions[v].y = h[v];
    for (MeshDesc::Face& f : m.faces) {
        const float y = (m.positions[f.v[0]].y + m.positions[f.v[1]].y + m.positions[f.v[2]].y) / 3;
        for (const auto& [above, mat] : p.bands)
            if (y >= above) f.material = mat;
    }
    computeSmoothNormals(m);
    return m;
}

float waterHeight(const WaterParams& p, float x, float z) {
    double y = 0;
    for (const Wave& w : kWaves) {
        const double a = double(w.angle) * double(kPi) / 180.0, k = 2 * double(kPi) / double(w.wavelength);
        y += double(w.amplitude) * std::sin(k * (std::cos(a) * double(x) + std::sin(a) * double(z)) + double(w.phase));
    }
    return p.level + p.waves * float(y);
}

MeshDesc makeWater(uint32_t material, const WaterParams& p) {
    RB_CHECK(p.cells >= 1 && p.size > 0);
    MeshDesc m = gridMesh(p.cells, p.size, material);
    m.name = "water";
    for (Vec3& v : m.positions) {
        const float x = v.x, z = v.z;
        v.y = waterHeight(p, x, z);
        // Normal of y = f(x, z) is (-f_x, 1, -f_z), derivatives of the sines in closed form.
        double fx = 0, fz = 0;
        for (const Wave& w : kWaves) {
            const double a = double(w.angle) * double(kPi) / 180.0, k = 2 * double(kPi) / double(w.wavelength);
            const double c = double(p.waves) * double(w.amplitude) * k *
                             std::cos(k * (std::cos(a) * double(x) + std::sin(a) * double(z)) + double(w.phase));
            fx += c * std::cos(a);
            fz += c * std::sin(a);
        }
        m.normals.push_back(normalize(Vec3(float(-fx), 1.0f, float(-fz))));
    }
    for (MeshDesc::Face& f : m.faces) f.n = f.v;
    return m;
}

}  // namespace rb
