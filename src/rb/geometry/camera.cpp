#include "rb/geometry/camera.h"

#include "rb/core/check.h"
#include "rb/core/math.h"

#include <cmath>

namespace rb {

Camera::Camera(const CameraDesc& desc) : m_desc(desc) {
    RB_CHECK(desc.width > 0 && desc.height > 0);
    m_forward = normalize(desc.lookAt - desc.position);
    // Raster +x must be screen right: right = forward x up for a y-up, look-along-z
    // camera gives -x, matching the Cornell data (red wall at x=556 on the left).
    m_right = normalize(cross(m_forward, desc.up));
    m_upv = cross(m_right, m_forward);
    m_tanHalfV = std::tan(0.5f * desc.vfovDegrees * kPi / 180.0f);
    m_tanHalfH = m_tanHalfV * float(desc.width) / float(desc.height);
    m_pixelArea = (2 * m_tanHalfH / float(desc.width)) * (2 * m_tanHalfV / float(desc.height));
}

std::optional<Vec2> Camera::project(Vec3 p) const {
    Vec3 v = p - m_desc.position;
    float z = dot(v, m_forward);
    if (z <= 0) return std::nullopt;
    float sx = dot(v, m_right) / z, sy = dot(v, m_upv) / z;
    float x = (sx / m_tanHalfH + 1.0f) * 0.5f * float(m_desc.width);
    float y = (1.0f - sy / m_tanHalfV) * 0.5f * float(m_desc.height);
    if (!(x >= 0 && x < float(m_desc.width) && y >= 0 && y < float(m_desc.height))) return std::nullopt;
    return Vec2(x, y);
}

float Camera::importance(Vec3 dir) const {
    float c = dot(dir, m_forward);
    if (c <= 0) return 0.0f;
    // We is zero off the film: without this a light tracer that forgot the
    // project() test would splat light from outside the field of view.
    float sx = dot(dir, m_right) / c, sy = dot(dir, m_upv) / c;
    if (!(std::fabs(sx) <= m_tanHalfH && std::fabs(sy) <= m_tanHalfV)) return 0.0f;
    return 1.0f / (m_pixelArea * c * c * c * c);
}

}  // namespace rb
