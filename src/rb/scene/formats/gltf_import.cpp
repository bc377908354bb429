#include "rb/scene/formats/gltf_import.h"

#include "rb/bsdf/microfacet.h"
#include "rb/core/error.h"
#include "rb/core/text.h"
#include "rb/geometry/affine.h"
#include "rb/scene/formats/json_reader.h"
#include "rb/scene/formats/text_file.h"
#include "rb/scene/shapes.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

namespace fs = std::filesystem;

namespace rb {

void conductorFromReflectance(Rgb f0, Rgb edgeTint, Rgb& eta, Rgb& k) {
    for (int c = 0; c < 3; ++c) {
        // r = 1 needs an infinite k; 0.99 is brighter than any real metal.
        const double r = std::clamp(double(f0[c]), 0.0, 0.99), g = std::clamp(double(edgeTint[c]), 0.0, 1.0);
        const double nMin = (1 - r) / (1 + r), nMax = (1 + std::sqrt(r)) / (1 - std::sqrt(r));
        const double n = g * nMin + (1 - g) * nMax;
        const double k2 = (r * (n + 1) * (n + 1) - (n - 1) * (n - 1)) / (1 - r);
        eta[c] = float(n);
        k[c] = float(std::sqrt(std::max(k2, 0.0)));
    }
}

namespace {

std::string ptr(const std::string& array, size_t i) { return "/" + array + "/" + std::to_string(i); }

// The extensions whose meaning we read; any other one is named in one warning
// (or is an error when the file requires it).
const std::set<std::string> kUnderstood = {"KHR_materials_transmission", "KHR_materials_ior",
                                           "KHR_materials_emissive_strength"};

class GltfReader {
public:
    GltfReader(const std::string& path) : m_path(path) {}

    SceneDesc read(const std::string* bytes) {
        const bool binary = fs::path(m_path).extension() == ".glb" || fs::path(m_path).extension() == ".GLB";
        if (bytes->size() >= (size_t(1) << 32)) throw InputError(FileLoc{m_path}, "larger than the 4 GiB glTF allows");
        // Our own parse of the JSON first: syntax errors get a line and column,
        // and every later error finds the line of its JSON pointer.
        m_doc = std::make_unique<JsonDoc>(m_path, binary ? glbJsonChunk(*bytes) : *bytes);

        tinygltf::TinyGLTF loader;
        // Textures become their factors, so their pixels are not decoded.
        loader.SetImageLoader(
            [](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
                return true;
            },
            nullptr);
        std::string err, warn;
        const std::string base = fs::path(m_path).parent_path().string();
        const bool ok = binary ? loader.LoadBinaryFromMemory(&m_model, &err, &warn,
                                                             reinterpret_cast<const unsigned char*>(bytes->data()),
                                                             unsigned(bytes->size()), base)
                               : loader.LoadASCIIFromString(&m_model, &err, &warn, bytes->data(),
                                                            unsigned(bytes->size()), base);
        if (!ok) throw InputError(FileLoc{m_path}, "invalid glTF: " + firstLine(err.empty() ? warn : err));

        checkExtensions();
        SceneDesc d;
        d.name = fs::path(m_path).stem().string();
        d.source = m_path;
        m_desc = &d;
        for (int root : rootNodes()) visit(root, Affine{}, 0);
        if (!m_textured.empty())
            warn_(m_textured, std::to_string(m_texturedCount) +
                                  " material(s) use textures; each texture is replaced by its factor");
        if (!m_alpha.empty()) warn_(m_alpha, "alphaMode is ignored: every surface is opaque");
        if (!m_skipped.empty()) warn_(m_skipped, "point and line primitives are skipped");
        if (!m_unknownExtensions.empty()) {
            std::string names;
            for (const std::string& e : m_unknownExtensions) names += (names.empty() ? "" : ", ") + e;
            warn_("/extensionsUsed", "extensions ignored: " + names);
        }
        return d;
    }

private:
    static std::string firstLine(const std::string& s) {
        std::string l = s.substr(0, s.find('\n'));
        while (!l.empty() && (l.back() == '\r' || l.back() == ' ')) l.pop_back();
        return l.empty() ? "unreadable file" : l;
    }

    // The JSON chunk of a GLB (glTF 2.0 §4.4): a 12-byte header, then chunks of
    // (length, type, data). A file too short for it is left to tinygltf's check.
    std::string glbJsonChunk(const std::string& b) const {
        auto u32 = [&](size_t at) {
            uint32_t v = 0;
            std::memcpy(&v, b.data() + at, 4);
            return v;
        };
        if (b.size() < 20 || b.compare(0, 4, "glTF") != 0 || u32(16) != 0x4E4F534Au)
            throw InputError(FileLoc{m_path}, "invalid glTF: not a binary glTF file (no glTF header and JSON chunk)");
        const uint32_t len = u32(12);
        if (len > b.size() - 20) throw InputError(FileLoc{m_path}, "invalid glTF: the JSON chunk runs past the end of the file");
        return b.substr(20, len);
    }

    [[noreturn]] void fail(const std::string& pointer, const std::string& what) const { m_doc->fail(pointer, what); }
    void warn_(const std::string& pointer, const std::string& what) {
        m_desc->warnings.push_back(m_doc->loc(pointer).str() + ": warning: " + pointer + ": " + what);
    }

    void checkExtensions() {
        for (size_t i = 0; i < m_model.extensionsRequired.size(); ++i)
            if (!kUnderstood.count(m_model.extensionsRequired[i]))
                fail(ptr("extensionsRequired", i), "required extension \"" + m_model.extensionsRequired[i] +
                                                       "\" is not supported");
        for (const std::string& e : m_model.extensionsUsed)
            if (!kUnderstood.count(e)) m_unknownExtensions.push_back(e);
    }

    std::vector<int> rootNodes() const {
        std::vector<int> roots;
        if (!m_model.scenes.empty()) {
            const int s = m_model.defaultScene >= 0 ? m_model.defaultScene : 0;
            if (size_t(s) >= m_model.scenes.size()) fail("/scene", "scene " + std::to_string(s) + " does not exist");
            roots = m_model.scenes[size_t(s)].nodes;
            for (size_t i = 0; i < roots.size(); ++i)
                if (roots[i] < 0 || size_t(roots[i]) >= m_model.nodes.size())
                    fail(ptr("scenes", size_t(s)) + "/nodes/" + std::to_string(i),
                         "node " + std::to_string(roots[i]) + " does not exist");
            return roots;
        }
        // No scene: every node that is nobody's child.
        std::vector<bool> child(m_model.nodes.size());
        for (const auto& n : m_model.nodes)
            for (int c : n.children)
                if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
        for (size_t i = 0; i < child.size(); ++i)
            if (!child[i]) roots.push_back(int(i));
        return roots;
    }

    Affine localTransform(const tinygltf::Node& n, const std::string& p) const {
        auto finite = [&](const std::vector<double>& v, const std::string& key) {
            for (size_t i = 0; i < v.size(); ++i)
                if (!std::isfinite(v[i]) || std::fabs(v[i]) > 1e30)
                    fail(p + "/" + key + "/" + std::to_string(i), "is not a finite number of sensible size");
        };
        if (!n.matrix.empty()) {
            if (n.matrix.size() != 16) fail(p + "/matrix", "needs 16 numbers");
            finite(n.matrix, "matrix");
            // Column-major (glTF 2.0 §3.5.3); the last row must be 0 0 0 1.
            const std::vector<double>& c = n.matrix;
            if (c[3] != 0 || c[7] != 0 || c[11] != 0 || c[15] != 1)
                fail(p + "/matrix", "is not affine (its last row must be 0 0 0 1)");
            return Affine::fromColumns(c.data());
        }
        Affine m;
        if (!n.translation.empty()) {
            if (n.translation.size() != 3) fail(p + "/translation", "needs 3 numbers");
            finite(n.translation, "translation");
            m = Affine::translate(n.translation[0], n.translation[1], n.translation[2]);
        }
        if (!n.rotation.empty()) {
            if (n.rotation.size() != 4) fail(p + "/rotation", "needs 4 numbers (a quaternion x, y, z, w)");
            finite(n.rotation, "rotation");
            double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
            const double len = std::sqrt(x * x + y * y + z * z + w * w);
            if (!(len > 0)) fail(p + "/rotation", "is the zero quaternion");
            x /= len, y /= len, z /= len, w /= len;
            Affine r;
            r.a[0][0] = 1 - 2 * (y * y + z * z), r.a[0][1] = 2 * (x * y - z * w), r.a[0][2] = 2 * (x * z + y * w);
            r.a[1][0] = 2 * (x * y + z * w), r.a[1][1] = 1 - 2 * (x * x + z * z), r.a[1][2] = 2 * (y * z - x * w);
            r.a[2][0] = 2 * (x * z - y * w), r.a[2][1] = 2 * (y * z + x * w), r.a[2][2] = 1 - 2 * (x * x + y * y);
            m = m * r;
        }
        if (!n.scale.empty()) {
            if (n.scale.size() != 3) fail(p + "/scale", "needs 3 numbers");
            finite(n.scale, "scale");
            m = m * Affine::scale(n.scale[0], n.scale[1], n.scale[2]);
        }
        return m;
    }

    void visit(int index, const Affine& parent, int depth) {
        const std::string p = ptr("nodes", size_t(index));
        if (depth > 64 || m_onPath.count(index)) fail(p, "the node hierarchy has a cycle or is deeper than 64 levels");
        m_onPath.insert(index);
        const tinygltf::Node& n = m_model.nodes[size_t(index)];
        const Affine world = parent * localTransform(n, p);
        if (n.mesh >= 0) addMesh(n, world, p);
        if (n.camera >= 0 && !m_desc->camera) readCamera(n, world, p);
        for (size_t i = 0; i < n.children.size(); ++i) {
            const int c = n.children[i];
            if (c < 0 || size_t(c) >= m_model.nodes.size())
                fail(p + "/children/" + std::to_string(i), "node " + std::to_string(c) + " does not exist");
            visit(c, world, depth + 1);
        }
        m_onPath.erase(index);
    }

    void readCamera(const tinygltf::Node& n, const Affine& world, const std::string& p) {
        if (size_t(n.camera) >= m_model.cameras.size()) fail(p + "/camera", "camera " + std::to_string(n.camera) + " does not exist");
        const tinygltf::Camera& cam = m_model.cameras[size_t(n.camera)];
        if (cam.type != "perspective") return;   // the first perspective one
        const std::string cp = ptr("cameras", size_t(n.camera)) + "/perspective";
        const double yfov = cam.perspective.yfov, aspect = cam.perspective.aspectRatio;
        if (!(yfov > 0 && yfov < M_PI)) fail(cp + "/yfov", "must be in (0, π) radians");
        if (!(aspect >= 0 && aspect < 1e4)) fail(cp + "/aspectRatio", "must be positive");
        CameraDesc c;
        // A glTF camera looks down its local -z with +y up (glTF 2.0 §3.10.1).
        c.position = world.point(Vec3(0, 0, 0));
        const Vec3 forward = world.vector(Vec3(0, 0, -1)), up = world.vector(Vec3(0, 1, 0));
        if (!(length(forward) > 0) || !(length(cross(forward, up)) > 0))
            fail(p, "the camera's transform collapses its view direction");
        c.lookAt = c.position + normalize(forward);
        c.up = normalize(up);
        if (world.determinant() < 0) warn_(p, "the camera's transform mirrors; the image is the mirror image of the view");
        c.vfovDegrees = float(yfov * 180.0 / M_PI);
        c.height = 256;
        c.width = aspect > 0 ? std::clamp(int(std::lround(256 * aspect)), 1, 16384) : 256;
        m_desc->camera = c;
    }

    // Calls f(i, bytes) for each of the accessor's elements after checking
    // that all of them lie inside its buffer view and buffer.
    template <class F>
    void forEachElement(int index, const std::string& from, int type, std::vector<int> componentTypes, F&& f) const {
        if (index < 0 || size_t(index) >= m_model.accessors.size())
            fail(from, "accessor " + std::to_string(index) + " does not exist");
        const std::string p = ptr("accessors", size_t(index));
        const tinygltf::Accessor& a = m_model.accessors[size_t(index)];
        if (a.sparse.isSparse) fail(p + "/sparse", "sparse accessors are not supported");
        if (a.type != type) fail(p + "/type", std::string("must be ") + (type == TINYGLTF_TYPE_VEC3 ? "VEC3" : "SCALAR"));
        if (std::find(componentTypes.begin(), componentTypes.end(), a.componentType) == componentTypes.end())
            fail(p + "/componentType", "component type " + std::to_string(a.componentType) + " is not allowed here");
        if (a.count == 0) return;
        if (a.bufferView < 0 || size_t(a.bufferView) >= m_model.bufferViews.size())
            fail(p + "/bufferView", "missing or not an existing buffer view");
        const tinygltf::BufferView& v = m_model.bufferViews[size_t(a.bufferView)];
        const std::string vp = ptr("bufferViews", size_t(a.bufferView));
        if (v.buffer < 0 || size_t(v.buffer) >= m_model.buffers.size()) fail(vp + "/buffer", "not an existing buffer");
        const std::vector<unsigned char>& data = m_model.buffers[size_t(v.buffer)].data;
        if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset)
            fail(vp, "runs past the end of buffer " + std::to_string(v.buffer));
        const size_t elem = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType))) *
                            size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
        const size_t stride = v.byteStride ? v.byteStride : elem;
        if (stride < elem) fail(vp + "/byteStride", "is smaller than one element");
        if (a.byteOffset > v.byteLength || elem > v.byteLength - a.byteOffset ||
            (a.count - 1) > (v.byteLength - a.byteOffset - elem) / stride)
            fail(p, std::to_string(a.count) + " elements run past the end of buffer view " + std::to_string(a.bufferView));
        const unsigned char* base = data.data() + v.byteOffset + a.byteOffset;
        for (size_t i = 0; i < a.count; ++i) f(i, base + i * stride, a.componentType);
    }

    std::vector<Vec3> readVec3(int index, const std::string& from) const {
        std::vector<Vec3> out;
        forEachElement(index, from, TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, [&](size_t i, const unsigned char* b, int) {
            float v[3];
            std::memcpy(v, b, sizeof v);
            if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
                fail(ptr("accessors", size_t(index)), "element " + std::to_string(i) + " is not finite");
            out.emplace_back(v[0], v[1], v[2]);
        });
        return out;
    }

    std::vector<uint32_t> readIndices(int index, const std::string& from, size_t vertices) const {
        std::vector<uint32_t> out;
        forEachElement(index, from, TINYGLTF_TYPE_SCALAR,
                       {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                        TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                       [&](size_t i, const unsigned char* b, int component) {
                           uint32_t v = 0;
                           if (component == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) v = *b;
                           else if (component == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
                               uint16_t s;
                               std::memcpy(&s, b, 2);
                               v = s;
                           } else std::memcpy(&v, b, 4);
                           if (v >= vertices)
                               fail(ptr("accessors", size_t(index)), "index " + std::to_string(v) + " (element " +
                                                                         std::to_string(i) + ") is not below the " +
                                                                         std::to_string(vertices) + " vertices");
                           out.push_back(v);
                       });
        return out;
    }

    void addMesh(const tinygltf::Node& n, const Affine& world, const std::string& p) {
        if (size_t(n.mesh) >= m_model.meshes.size()) fail(p + "/mesh", "mesh " + std::to_string(n.mesh) + " does not exist");
        const tinygltf::Mesh& gm = m_model.meshes[size_t(n.mesh)];
        const std::string mp = ptr("meshes", size_t(n.mesh));
        MeshDesc mesh;
        mesh.name = !n.name.empty() ? n.name : !gm.name.empty() ? gm.name : "mesh" + std::to_string(n.mesh);
        for (size_t pi = 0; pi < gm.primitives.size(); ++pi) {
            const tinygltf::Primitive& prim = gm.primitives[pi];
            const std::string pp = mp + "/primitives/" + std::to_string(pi);
            if (prim.mode >= 0 && prim.mode < TINYGLTF_MODE_TRIANGLES) {
                if (m_skipped.empty()) m_skipped = pp + "/mode";
                continue;
            }
            if (prim.mode > TINYGLTF_MODE_TRIANGLE_FAN) fail(pp + "/mode", "unknown primitive mode " + std::to_string(prim.mode));
            const auto pos = prim.attributes.find("POSITION");
            if (pos == prim.attributes.end()) fail(pp + "/attributes", "has no POSITION");
            const std::vector<Vec3> positions = readVec3(pos->second, pp + "/attributes/POSITION");
            std::vector<Vec3> normals;
            if (auto nit = prim.attributes.find("NORMAL"); nit != prim.attributes.end()) {
                normals = readVec3(nit->second, pp + "/attributes/NORMAL");
                if (normals.size() != positions.size())
                    fail(pp + "/attributes/NORMAL", "has " + std::to_string(normals.size()) + " elements for " +
                                                        std::to_string(positions.size()) + " positions");
                for (const Vec3& v : normals)
                    if (!(length(v) > 0)) { normals.clear(); break; }   // flat shading rather than a NaN frame
            }
            std::vector<uint32_t> idx;
            if (prim.indices >= 0) {
                idx = readIndices(prim.indices, pp + "/indices", positions.size());
            } else {
                idx.resize(positions.size());
                for (size_t i = 0; i < idx.size(); ++i) idx[i] = uint32_t(i);
            }
            const uint32_t material = materialFor(prim.material, pp + "/material");
            const uint32_t vOffset = uint32_t(mesh.positions.size()), nOffset = uint32_t(mesh.normals.size());
            mesh.positions.insert(mesh.positions.end(), positions.begin(), positions.end());
            mesh.normals.insert(mesh.normals.end(), normals.begin(), normals.end());
            auto face = [&](uint32_t a, uint32_t b, uint32_t c) {
                MeshDesc::Face f;
                f.v = {vOffset + a, vOffset + b, vOffset + c};
                if (!normals.empty()) f.n = {nOffset + a, nOffset + b, nOffset + c};
                f.material = material;
                mesh.faces.push_back(std::move(f));
            };
            // Triangle lists, strips and fans as glTF 2.0 §3.7.2.1 orders their vertices.
            if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                for (size_t i = 0; i + 2 < idx.size(); ++i)
                    face(idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]);
            } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
                for (size_t i = 0; i + 2 < idx.size(); ++i) face(idx[i + 1], idx[i + 2], idx[0]);
            } else {
                if (idx.size() % 3 != 0)
                    fail(prim.indices >= 0 ? pp + "/indices" : pp + "/attributes/POSITION",
                         std::to_string(idx.size()) + " vertices do not make whole triangles");
                for (size_t i = 0; i < idx.size(); i += 3) face(idx[i], idx[i + 1], idx[i + 2]);
            }
        }
        if (mesh.faces.empty()) return;
        transformMesh(world, mesh);
        m_desc->meshes.push_back(std::move(mesh));
    }

    // A factor in [lo, hi]; `pointer` names it in messages.
    double factor(double v, const std::string& pointer, double lo, double hi) const {
        if (!std::isfinite(v) || v < lo || v > hi)
            fail(pointer, "must be a number in [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
        return v;
    }
    double extensionNumber(const tinygltf::Material& m, const std::string& mp, const std::string& ext,
                           const std::string& key, double def, double lo, double hi) const {
        const auto it = m.extensions.find(ext);
        if (it == m.extensions.end() || !it->second.Has(key)) return def;
        const tinygltf::Value& v = it->second.Get(key);
        const std::string p = mp + "/extensions/" + ext + "/" + key;
        if (!v.IsNumber()) fail(p, "must be a number");
        return factor(v.GetNumberAsDouble(), p, lo, hi);
    }

    uint32_t materialFor(int index, const std::string& from) {
        if (auto it = m_materials.find(index); it != m_materials.end()) return it->second;
        MaterialDesc d;
        if (index < 0) {
            // glTF 2.0 §3.9.6: without a material, every factor has its default
            // (base colour 1, metallic 1, roughness 1).
            d.name = "gltf-default";
            d.type = MaterialType::Conductor;
            conductorFromReflectance(Rgb(1.0f), Rgb(1.0f), d.eta, d.k);
            d.roughness = 1;
        } else {
            if (size_t(index) >= m_model.materials.size()) fail(from, "material " + std::to_string(index) + " does not exist");
            d = mapMaterial(size_t(index));
        }
        d.loc = m_doc->loc(index < 0 ? from : ptr("materials", size_t(index)));
        m_desc->materials.push_back(d);
        return m_materials[index] = uint32_t(m_desc->materials.size() - 1);
    }

    MaterialDesc mapMaterial(size_t i) {
        const tinygltf::Material& m = m_model.materials[i];
        const std::string mp = ptr("materials", i), pbr = mp + "/pbrMetallicRoughness";
        const auto& pm = m.pbrMetallicRoughness;
        MaterialDesc d;
        d.name = m.name.empty() ? "material" + std::to_string(i) : m.name;
        if (pm.baseColorFactor.size() != 4) fail(pbr + "/baseColorFactor", "needs 4 numbers");
        Rgb base;
        for (int c = 0; c < 3; ++c)
            base[c] = float(factor(pm.baseColorFactor[size_t(c)], pbr + "/baseColorFactor/" + std::to_string(c), 0, 1));
        const double metallic = factor(pm.metallicFactor, pbr + "/metallicFactor", 0, 1);
        const double roughness = factor(pm.roughnessFactor, pbr + "/roughnessFactor", 0, 1);
        // glTF's GGX α is the square of its perceptual roughness (glTF 2.0
        // appendix B.3.2); a mirror (α = 0) gets the least α our BSDFs take.
        const float alpha = std::max(float(roughness * roughness), kMinAlpha);
        const double transmission = extensionNumber(m, mp, "KHR_materials_transmission", "transmissionFactor", 0, 0, 1);
        const double ior = extensionNumber(m, mp, "KHR_materials_ior", "ior", 1.5, 1, 100);

        if (metallic != 0 && metallic != 1)
            warn_(pbr + "/metallicFactor", "a mix of metal and non-metal is read as " +
                                               std::string(metallic >= 0.5 ? "metal" : "non-metal"));
        if (metallic >= 0.5) {
            d.type = MaterialType::Conductor;
            conductorFromReflectance(base, base, d.eta, d.k);
            d.roughness = alpha;
        } else if (transmission > 0) {
            if (std::fabs(ior - 1) <= 1e-4)
                fail(mp + "/extensions/KHR_materials_ior/ior", "an ior of 1 with transmission is not supported (refraction would be a delta)");
            if (transmission < 1) warn_(mp + "/extensions/KHR_materials_transmission/transmissionFactor",
                                        "partial transmission is read as a fully transmitting dielectric");
            d.type = MaterialType::Dielectric;
            d.ior = float(ior);
            d.roughness = alpha;
            d.tint = base;
        } else if (roughness >= 1) {
            d.type = MaterialType::Lambert;
            d.reflectance = base;
        } else {
            // A glossy plastic: the dielectric specular of ior 1.5 (F0 = 0.04)
            // over a diffuse base, its lobe width matched by n = 2/α² − 2
            // (Walter et al. 2007, §5.2), capped where Phong turns into a mirror.
            d.type = MaterialType::Phong;
            d.ks = Rgb(0.04f);
            d.kd = base * 0.96f;
            d.exponent = float(std::min(2.0 / std::max(double(alpha) * double(alpha), 1e-12) - 2.0, 10000.0));
        }

        if (m.emissiveFactor.size() != 3) fail(mp + "/emissiveFactor", "needs 3 numbers");
        const double strength =
            extensionNumber(m, mp, "KHR_materials_emissive_strength", "emissiveStrength", 1, 0, 1e30);
        for (int c = 0; c < 3; ++c) {
            const double e = factor(m.emissiveFactor[size_t(c)], mp + "/emissiveFactor/" + std::to_string(c), 0, 1e30);
            if (e > 1 && !m_emissiveWarned) {
                m_emissiveWarned = true;
                warn_(mp + "/emissiveFactor", "values above 1 are outside glTF's range (use "
                                              "KHR_materials_emissive_strength); read as given");
            }
            d.emission[c] = float(e * strength);
            if (!std::isfinite(d.emission[c])) fail(mp + "/emissiveFactor", "times the emissive strength is too large");
        }
        if (m.alphaMode != "OPAQUE" && m_alpha.empty()) m_alpha = mp + "/alphaMode";
        if (pm.baseColorTexture.index >= 0 || pm.metallicRoughnessTexture.index >= 0 || m.emissiveTexture.index >= 0 ||
            m.normalTexture.index >= 0 || m.occlusionTexture.index >= 0) {
            if (m_textured.empty()) m_textured = mp;
            ++m_texturedCount;
        }
        return d;
    }

    std::string m_path;
    std::unique_ptr<JsonDoc> m_doc;
    tinygltf::Model m_model;
    SceneDesc* m_desc = nullptr;
    std::set<int> m_onPath;
    std::map<int, uint32_t> m_materials;   // glTF material index (-1: none) -> ours
    std::string m_textured, m_alpha, m_skipped;   // the first place of each, for one warning
    int m_texturedCount = 0;
    bool m_emissiveWarned = false;
    std::vector<std::string> m_unknownExtensions;
};

}  // namespace

SceneDesc parseGltf(const std::string& path, const std::string& bytes) { return GltfReader(path).read(&bytes); }

SceneDesc readGltfScene(const std::string& path) {
    std::optional<std::string> bytes = readWholeFile(path);
    if (!bytes) throw InputError(FileLoc{path}, "file not found or unreadable");
    return parseGltf(path, *bytes);
}

}  // namespace rb
