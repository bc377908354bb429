#pragma once
// Built-in shapes (quad, box, sphere) as polygon meshes in object space, and
// the affine transform that places them (and imported meshes) in the world.

#include "rb/geometry/affine.h"
#include "rb/scene/scene_desc.h"

namespace rb {

/// x -> R S x + t: scale, then rotate (axis-angle), then translate.
class Transform {
public:
    Transform() = default;
    /// scale components must be > 0 (the parser checks); axis need not be unit.
    Transform(Vec3 translate, Vec3 rotationAxis, float rotationDegrees, Vec3 scale);

    Vec3 point(Vec3 p) const;
    /// Normals transform by the inverse transpose, R S^-1 (then renormalize).
    Vec3 normal(Vec3 n) const;
    /// Transforms positions and normals of `mesh` in place. Positive scales keep
    /// the winding, so front faces stay front faces.
    void apply(MeshDesc& mesh) const;
    bool isIdentity() const { return m_identity; }

private:
    Vec3 m_rot[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};   // rows of R
    Vec3 m_scale{1, 1, 1};
    Vec3 m_translate;
    bool m_identity = true;
};

/// Transforms positions and normals of `mesh` in place by a general affine
/// map. A mirroring map (negative determinant) also reverses every face's
/// vertex order, so that the counter-clockwise side, and with it the emitting
/// side, is the image of the side that was the front before.
void transformMesh(const Affine& m, MeshDesc& mesh);

/// Gives faces without normals smooth vertex normals: per position, the
/// area-weighted sum of the normals of the faces around it (faces that have
/// normals keep them).
void computeSmoothNormals(MeshDesc& mesh);

/// Square [-1,1]² in the z = 0 plane, front side +z (one quad face).
MeshDesc makeQuad(uint32_t material);
/// Cube [-1,1]³ with six quad faces, fronts outward (inward = true: into the box).
MeshDesc makeBox(uint32_t material, bool inward);
/// Unit sphere from a subdivided icosahedron: 20·4^level triangles, fronts
/// outward unless inward; smooth: vertex normals = radial directions.
MeshDesc makeIcosphere(uint32_t material, int level, bool inward, bool smooth);
/// Unit sphere on a longitude/latitude grid: `segments` around the z axis,
/// `rings` from pole to pole (triangles at the poles, quads elsewhere).
MeshDesc makeUvSphere(uint32_t material, int segments, int rings, bool inward, bool smooth);

}  // namespace rb
