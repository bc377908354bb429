#include "rb/transport/bundle/visibility_map.h"

#include "rb/core/check.h"
#include "rb/core/frame.h"

namespace rb {

MapFrame makeMapFrame(Vec3 d, Vec3 center, float radius, int n, float angle, Vec2 jitter) {
    RB_CHECK(n >= 1);
    MapFrame m;
    m.d = d;
    Frame f(d);
    // Rotation about d by the random angle: with it, the lattice orientation is
    // uniform whatever the basis Frame(d) happens to pick.
    float c = std::cos(angle), s = std::sin(angle);
    m.u = f.s * c + f.t * s;
    m.v = f.t * c - f.s * s;
    m.center = center;
    // A hair larger than the bounding sphere so that rounding cannot push a
    // vertex outside the covered square.
    m.radius = radius > 0 ? double(radius) * 1.0001 + 1e-6 : 1.0;
    m.n = n;
    m.setDelta(2.0 * m.radius / double(n));
    m.jitterX = double(jitter.x);
    m.jitterY = double(jitter.y);
    return m;
}

}  // namespace rb
