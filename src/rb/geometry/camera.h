#pragma once
// Pinhole camera. Raster coordinates: x right in [0, width), y down in
// [0, height); pixel (i, j) covers [i, i+1) x [j, j+1).

#include "rb/core/vec.h"

#include <optional>

namespace rb {

struct Ray {
    Vec3 o, d;                 ///< origin and unit direction
    float tMin = 0.0f;
    float tMax = INFINITY;
};

struct CameraDesc {
    Vec3 position{0, 0, 0};
    Vec3 lookAt{0, 0, 1};
    Vec3 up{0, 1, 0};
    float vfovDegrees = 40.0f;
    int width = 256, height = 256;
};

class Camera {
public:
    Camera() : Camera(CameraDesc{}) {}
    explicit Camera(const CameraDesc& desc);

    const CameraDesc& desc() const { return m_desc; }
    int width() const { return m_desc.width; }
    int height() const { return m_desc.height; }
    Vec3 position() const { return m_desc.position; }
    Vec3 forward() const { return m_forward; }

    /// Primary ray through raster point `raster`. Inline: called, it returned
    /// the ray through memory that the item buffer's copy then waited on.
    Ray generateRay(Vec2 raster) const {
        const float sx = (2.0f * raster.x / float(m_desc.width) - 1.0f) * m_tanHalfH;
        const float sy = (1.0f - 2.0f * raster.y / float(m_desc.height)) * m_tanHalfV;
        return Ray{m_desc.position, normalize(m_forward + m_right * sx + m_upv * sy)};
    }
    /// Raster point that world point p projects to, if it lies in front of the
    /// camera and inside the film.
    std::optional<Vec2> project(Vec3 p) const;
    /// Importance We(dir) of the pinhole for direction `dir` (unit, leaving the
    /// camera), normalised so that a pixel measures the average radiance over
    /// its footprint: ∫_pixel We cosθ dω = 1, so We = 1 / (A_pixel · cos^4 θ)
    /// where A_pixel is the pixel's area on the image plane at distance 1
    /// [Veach 1997 §10.3; pbrt-v3 §16.1]. Zero outside the film.
    /// A light-tracing vertex x, at distance d from the pinhole, carrying power
    /// β (already divided by the number of paths) and scattered by f towards the
    /// camera adds β · f · |cosθ_x| · We(dir) · cosθ / d² to the pixel that
    /// project(x) returns (θ_x: at x, between its normal and the camera).
    float importance(Vec3 dir) const;
    /// Area of one pixel on the image plane at distance 1 from the pinhole.
    float pixelArea() const { return m_pixelArea; }

private:
    CameraDesc m_desc;
    Vec3 m_forward, m_right, m_upv;   // orthonormal; m_right points to raster +x
    float m_tanHalfV = 0, m_tanHalfH = 0;
    float m_pixelArea = 0;
};

}  // namespace rb
