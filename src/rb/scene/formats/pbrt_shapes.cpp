#include "rb/scene/formats/pbrt_shapes.h"

#include "rb/scene/formats/ply_reader.h"
#include "rb/scene/formats/text_file.h"
#include "rb/scene/shapes.h"

#include <algorithm>
#include <optional>

namespace fs = std::filesystem;

namespace rb::pbrt {

namespace {

void reverseFace(MeshDesc::Face& f) {
    std::reverse(f.v.begin(), f.v.end());
    std::reverse(f.n.begin(), f.n.end());
}

// The sign of (counter-clockwise area vector) · (sum of the shading normals),
// in double so that slivers get a side too. Newell's method for the area vector.
double sideOfNormals(const MeshDesc& m, const MeshDesc::Face& f) {
    double g[3] = {0, 0, 0}, s[3] = {0, 0, 0};
    for (size_t i = 0; i < f.v.size(); ++i) {
        const Vec3 a = m.positions[f.v[i]], b = m.positions[f.v[(i + 1) % f.v.size()]];
        g[0] += double(a.y) * double(b.z) - double(a.z) * double(b.y);
        g[1] += double(a.z) * double(b.x) - double(a.x) * double(b.z);
        g[2] += double(a.x) * double(b.y) - double(a.y) * double(b.x);
    }
    for (uint32_t i : f.n) {
        s[0] += double(m.normals[i].x);
        s[1] += double(m.normals[i].y);
        s[2] += double(m.normals[i].z);
    }
    return g[0] * s[0] + g[1] * s[1] + g[2] * s[2];
}

// Makes every face counter-clockwise about the side its shading normals
// point to (pbrt-v4 turns the geometric normal towards the shading normal
// of meshes with "N": SetShadingGeometry(..., true) in interaction.h).
// Faces without normals, or whose normals cancel, follow `flip`.
void orientAlongNormals(MeshDesc& m, bool flip) {
    for (MeshDesc::Face& f : m.faces) {
        if (f.n.empty()) {
            if (flip) reverseFace(f);
            continue;
        }
        const double d = sideOfNormals(m, f);
        if (d < 0 || (d == 0 && flip)) reverseFace(f);
    }
}

// trianglemesh (perFace 3) and bilinearmesh (perFace 4), Triangle::CreateMesh
// and BilinearPatch::CreateMesh in shapes.cpp.
MeshDesc polygonMesh(ParamList& p, size_t perFace, const std::string& name) {
    const std::vector<double> P = p.numbers("P", "point3", 3);
    if (P.empty()) p.failHere("no \"point3 P\"");
    const size_t nP = P.size() / 3;
    std::vector<double> idx;
    if (const Param* q = p.get("indices", {"integer"})) {
        idx = q->numbers;
        if (idx.empty() || idx.size() % perFace != 0)
            p.fail(*q, "expected a non-zero multiple of " + std::to_string(perFace) + " values, got " +
                           std::to_string(idx.size()));
        for (size_t i = 0; i < idx.size(); ++i)
            if (idx[i] < 0 || idx[i] >= double(nP))
                throw InputError(q->numberLocs[i], p.context() + ": " + q->decl() + ": index " +
                                                       std::to_string(int64_t(idx[i])) + " out of range (" +
                                                       std::to_string(nP) + " points)");
    } else if (nP == perFace) {
        for (size_t i = 0; i < perFace; ++i) idx.push_back(double(i));   // one face, as pbrt-v4 allows
    } else {
        p.failHere("no \"integer indices\" (required unless there are exactly " + std::to_string(perFace) + " points)");
    }
    const std::vector<double> N = p.numbers("N", "normal", 3);
    if (!N.empty() && N.size() != P.size())
        p.fail(*p.get("N", {"normal"}), std::to_string(N.size() / 3) + " normals for " + std::to_string(nP) + " points");
    if (p.has("uv")) {
        p.ignoreSilently("uv");
        p.warnings().once("uv", p.loc(), p.context() + ": \"uv\" ignored (no textures); later ones without a warning");
    }
    p.ignore("S", "shading tangents are not used");
    p.ignoreSilently("faceIndices");   // only for ptex textures
    MeshDesc m;
    m.name = name;
    for (size_t i = 0; i < nP; ++i) m.positions.emplace_back(float(P[3 * i]), float(P[3 * i + 1]), float(P[3 * i + 2]));
    for (size_t i = 0; i < N.size() / 3; ++i) m.normals.emplace_back(float(N[3 * i]), float(N[3 * i + 1]), float(N[3 * i + 2]));
    for (size_t f = 0; f < idx.size(); f += perFace) {
        MeshDesc::Face face;
        // A bilinear patch is p00 p10 p01 p11; as a polygon p00 p10 p11 p01,
        // counter-clockwise about pbrt's n = dpdu x dpdv = (p10-p00) x (p01-p00).
        const size_t order3[] = {0, 1, 2}, order4[] = {0, 1, 3, 2};
        for (size_t k = 0; k < perFace; ++k) face.v.push_back(uint32_t(idx[f + (perFace == 4 ? order4[k] : order3[k])]));
        if (!m.normals.empty()) face.n = face.v;
        m.faces.push_back(std::move(face));
    }
    return m;
}

MeshDesc plyMesh(ParamList& p, const fs::path& searchDir) {
    const Param* q = p.get("filename", {"string"});
    if (!q) p.failHere("no \"string filename\"");
    const std::string name = p.single(*q).strings[0];
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0)
        p.fail(*q, "gzip-compressed PLY files are not supported; decompress \"" + name + "\" first");
    std::string lookedFor;
    const std::optional<std::string> path = findPbrtFile(searchDir, name, lookedFor);
    if (!path) p.fail(*q, "file not found: \"" + name + "\" (looked for " + lookedFor + ")");
    const std::optional<std::string> bytes = readWholeFile(*path);
    if (!bytes) p.fail(*q, "cannot read " + *path);
    if (const Param* disp = p.get("displacement", {"texture"})) p.fail(*disp, "displacement is not supported");
    p.ignoreSilently("edgelength");   // only with displacement
    const PlyMesh ply = parsePly(*path, *bytes);
    MeshDesc m;
    m.name = fs::path(name).stem().string();
    m.positions = ply.positions;
    m.normals = ply.normals;
    size_t skipped = 0;
    for (const auto& f : ply.faces) {
        // TriQuadMesh::ReadPLY (util/mesh.cpp) keeps triangles and quads only;
        // a quad becomes a bilinear patch whose n is the ring's counter-clockwise normal.
        if (f.size() != 3 && f.size() != 4) {
            ++skipped;
            continue;
        }
        MeshDesc::Face face;
        face.v = f;
        if (!m.normals.empty()) face.n = f;
        m.faces.push_back(std::move(face));
    }
    if (skipped > 0)
        p.warnings().add(q->loc, p.context() + ": " + std::to_string(skipped) +
                                     " faces with more than 4 vertices skipped, as pbrt-v4 skips them");
    return m;
}

// Sphere::Create (shapes.cpp): radius 1, full by default. Partial spheres are not supported.
MeshDesc sphere(ParamList& p) {
    const float radius = p.oneFloat("radius", 1);
    if (!(radius > 0)) p.fail(*p.get("radius", {"float"}), "must be positive");
    const float zmin = p.oneFloat("zmin", -radius), zmax = p.oneFloat("zmax", radius), phimax = p.oneFloat("phimax", 360);
    if (std::min(zmin, zmax) > -radius || std::max(zmin, zmax) < radius || phimax < 360)
        p.failHere("partial spheres (zmin, zmax, phimax) are not supported");
    MeshDesc mesh = makeIcosphere(0, 4, false, true);
    mesh.name = "sphere";
    for (Vec3& v : mesh.positions) v = v * radius;
    return mesh;
}

}  // namespace

MeshDesc makeShape(const std::string& type, ParamList& p, const ShapeState& s, const fs::path& searchDir) {
    if (const Param* a = p.get("alpha", {"float", "texture"}); a && (a->type == "texture" || p.single(*a).numbers[0] != 1))
        p.fail(*a, "alpha cut-outs are not supported");
    if (const Param* e = p.get("emissionfilename", {"string"})) p.fail(*e, "image-textured emission is not supported");
    MeshDesc mesh;
    const bool isSphere = type == "sphere";
    if (type == "trianglemesh") {
        mesh = polygonMesh(p, 3, "trianglemesh");
    } else if (type == "bilinearmesh") {
        mesh = polygonMesh(p, 4, "bilinearmesh");
    } else if (type == "plymesh") {
        mesh = plyMesh(p, searchDir);
    } else if (isSphere) {
        mesh = sphere(p);
    } else {
        p.failHere("unsupported shape type (supported: trianglemesh, plymesh, bilinearmesh, sphere)");
    }
    p.finish();

    if (!s.ctm.inverse()) p.failHere("the current transform is singular");
    // pbrt-v4's surface normal n, whose side emits (DiffuseAreaLight::L) and
    // is the outside of a dielectric:
    // - meshes (Triangle::InteractionFromIntersection, BilinearPatch): the
    //   counter-clockwise normal of the world-space face, flipped when
    //   ReverseOrientation xor the transform swaps handedness, then turned
    //   towards the shading normal N if there is one (which ReverseOrientation negates);
    // - spheres: the object-space outward normal flipped by the same xor,
    //   then transformed (Sphere::InteractionFromIntersection), so a
    //   mirroring transform turns it inward.
    // transformMesh() already reverses the faces of a transform that swaps
    // handedness, which leaves the ReverseOrientation part of the xor.
    const bool swapsHandedness = s.ctm.determinant() < 0;   // Transform::SwapsHandedness()
    transformMesh(s.ctm, mesh);
    if (isSphere) {
        orientAlongNormals(mesh, false);   // the transformed normals point outward
        if (s.reverseOrientation != swapsHandedness) {
            for (MeshDesc::Face& f : mesh.faces) reverseFace(f);
            for (Vec3& n : mesh.normals) n = -n;
        }
        // Sphere::Sample (shapes.h) flips only for ReverseOrientation: pbrt-v4's
        // light sampling and its intersections disagree about such a sphere's emitting side.
        if (s.emitting && swapsHandedness)
            p.failHere("an emitting sphere under a mirroring transform is not supported "
                       "(pbrt-v4's Sphere::Sample and Sphere::Intersect disagree on its side)");
    } else {
        if (s.reverseOrientation)
            for (Vec3& n : mesh.normals) n = -n;   // TriangleMesh: n = -n when reversed
        orientAlongNormals(mesh, s.reverseOrientation);
    }
    return mesh;
}

}  // namespace rb::pbrt
