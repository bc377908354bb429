#include "rb/scene/formats/ply_reader.h"

#include "rb/core/error.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>

namespace rb {

namespace {

enum class PlyType { I8, U8, I16, U16, I32, U32, F32, F64 };

std::optional<PlyType> parseType(const std::string& s) {
    if (s == "char" || s == "int8") return PlyType::I8;
    if (s == "uchar" || s == "uint8") return PlyType::U8;
    if (s == "short" || s == "int16") return PlyType::I16;
    if (s == "ushort" || s == "uint16") return PlyType::U16;
    if (s == "int" || s == "int32") return PlyType::I32;
    if (s == "uint" || s == "uint32") return PlyType::U32;
    if (s == "float" || s == "float32") return PlyType::F32;
    if (s == "double" || s == "float64") return PlyType::F64;
    return std::nullopt;
}

size_t typeSize(PlyType t) {
    switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    case PlyType::F64: return 8;
    }
    return 0;
}

struct Property {
    std::string name;
    PlyType type = PlyType::F32;
    bool isList = false;
    PlyType countType = PlyType::U8;
};

struct Element {
    std::string name;
    size_t count = 0;
    std::vector<Property> props;
    int line = 0;
};

std::vector<std::string> splitWords(const std::string& line) {
    std::istringstream is(line);
    std::vector<std::string> w;
    for (std::string s; is >> s;) w.push_back(s);
    return w;
}

// Reads binary values of either byte order with bounds checks.
class BinaryCursor {
public:
    BinaryCursor(const std::string& label, const std::string& bytes, size_t pos, bool bigEndian)
        : m_label(label), m_bytes(bytes), m_pos(pos), m_bigEndian(bigEndian) {}
    double read(PlyType t, const char* what) {
        const size_t n = typeSize(t);
        if (m_pos + n > m_bytes.size())
            throw InputError(FileLoc{m_label}, std::string("truncated binary data while reading ") + what);
        unsigned char b[8];
        std::memcpy(b, m_bytes.data() + m_pos, n);
        m_pos += n;
        uint64_t u = 0;
        // Assembled by shifts, so the host's own byte order never matters.
        for (size_t i = 0; i < n; ++i) u |= uint64_t(b[m_bigEndian ? n - 1 - i : i]) << (8 * i);
        switch (t) {
        case PlyType::I8: return double(int8_t(u));
        case PlyType::U8: return double(uint8_t(u));
        case PlyType::I16: return double(int16_t(u));
        case PlyType::U16: return double(uint16_t(u));
        case PlyType::I32: return double(int32_t(u));
        case PlyType::U32: return double(uint32_t(u));
        case PlyType::F32: { uint32_t v = uint32_t(u); float f; std::memcpy(&f, &v, 4); return double(f); }
        case PlyType::F64: { double d; std::memcpy(&d, &u, 8); return d; }
        }
        return 0;
    }

private:
    const std::string& m_label;
    const std::string& m_bytes;
    size_t m_pos;
    bool m_bigEndian;
};

// Reads whitespace-separated ASCII values, tracking line and column.
class AsciiCursor {
public:
    AsciiCursor(const std::string& label, const std::string& bytes, size_t pos, int line)
        : m_label(label), m_bytes(bytes), m_pos(pos), m_line(line), m_lineStart(pos) {}
    double read(const char* what) {
        while (m_pos < m_bytes.size() && std::isspace(static_cast<unsigned char>(m_bytes[m_pos]))) {
            if (m_bytes[m_pos] == '\n') { ++m_line; m_lineStart = m_pos + 1; }
            ++m_pos;
        }
        if (m_pos >= m_bytes.size())   // name the last line with data, not the empty end
            throw InputError(FileLoc{m_label, m_tokenLine > 0 ? m_tokenLine : m_line},
                             std::string("unexpected end of file while reading ") + what);
        const size_t start = m_pos;
        while (m_pos < m_bytes.size() && !std::isspace(static_cast<unsigned char>(m_bytes[m_pos]))) ++m_pos;
        m_tokenLine = m_line;
        m_tokenCol = int(start - m_lineStart) + 1;
        double v = 0;
        const auto [end, ec] = std::from_chars(m_bytes.data() + start, m_bytes.data() + m_pos, v);
        if (ec != std::errc() || end != m_bytes.data() + m_pos || !std::isfinite(v))
            throw InputError(tokenLoc(), std::string("bad number \"") + m_bytes.substr(start, m_pos - start) +
                                             "\" for " + what);
        return v;
    }
    FileLoc tokenLoc() const { return FileLoc{m_label, m_tokenLine, m_tokenCol}; }

private:
    const std::string& m_label;
    const std::string& m_bytes;
    size_t m_pos;
    int m_line;
    size_t m_lineStart;
    int m_tokenLine = 0, m_tokenCol = 0;
};

}  // namespace

PlyMesh parsePly(const std::string& label, const std::string& bytes) {
    // Header: ASCII lines up to "end_header".
    size_t pos = 0;
    int line = 0;
    auto nextLine = [&](std::string& out) {
        if (pos >= bytes.size()) return false;
        size_t e = bytes.find('\n', pos);
        if (e == std::string::npos) e = bytes.size();
        out = bytes.substr(pos, e - pos);
        if (!out.empty() && out.back() == '\r') out.pop_back();
        pos = e + 1;
        ++line;
        return true;
    };
    auto fail = [&](const std::string& msg) -> InputError { return InputError(FileLoc{label, line}, msg); };

    std::string l;
    if (!nextLine(l) || l != "ply") throw InputError(FileLoc{label, 1}, "not a PLY file (first line is not \"ply\")");
    bool binary = false, bigEndian = false, haveFormat = false, haveEnd = false;
    std::vector<Element> elements;
    while (nextLine(l)) {
        const auto w = splitWords(l);
        if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
        if (w[0] == "format") {
            if (w.size() < 2) throw fail("bad format line");
            if (w[1] == "ascii") binary = false;
            else if (w[1] == "binary_little_endian") binary = true;
            else if (w[1] == "binary_big_endian") binary = bigEndian = true;   // common in scanned data
            else throw fail("unknown PLY format \"" + w[1] + "\"");
            haveFormat = true;
        } else if (w[0] == "element") {
            if (w.size() != 3) throw fail("bad element line (expected: element NAME COUNT)");
            size_t n = 0;
            const auto [e, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), n);
            if (ec != std::errc() || e != w[2].data() + w[2].size()) throw fail("bad element count \"" + w[2] + "\"");
            elements.push_back({w[1], n, {}, line});
        } else if (w[0] == "property") {
            if (elements.empty()) throw fail("property before any element");
            Property p;
            if (w.size() == 5 && w[1] == "list") {
                auto ct = parseType(w[2]), it = parseType(w[3]);
                if (!ct || !it) throw fail("unknown property type in \"" + l + "\"");
                p = {w[4], *it, true, *ct};
            } else if (w.size() == 3) {
                auto t = parseType(w[1]);
                if (!t) throw fail("unknown property type \"" + w[1] + "\"");
                p = {w[2], *t, false, PlyType::U8};
            } else {
                throw fail("bad property line \"" + l + "\"");
            }
            elements.back().props.push_back(p);
        } else if (w[0] == "end_header") {
            haveEnd = true;
            break;
        } else {
            throw fail("unknown header keyword \"" + w[0] + "\"");
        }
    }
    if (!haveEnd) throw fail("header has no end_header");
    if (!haveFormat) throw fail("header has no format line");

    PlyMesh mesh;
    std::vector<FileLoc> faceLocs;   // where each face was read, for the index check
    bool sawVertex = false;
    AsciiCursor ascii(label, bytes, pos, line + 1);
    BinaryCursor bin(label, bytes, pos, bigEndian);
    for (const Element& el : elements) {
        const bool isVertex = el.name == "vertex", isFace = el.name == "face";
        int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, ilist = -1;
        for (int i = 0; i < int(el.props.size()); ++i) {
            const std::string& n = el.props[size_t(i)].name;
            const bool list = el.props[size_t(i)].isList;
            if (isVertex && !list) {
                if (n == "x") ix = i; else if (n == "y") iy = i; else if (n == "z") iz = i;
                else if (n == "nx") inx = i; else if (n == "ny") iny = i; else if (n == "nz") inz = i;
            }
            if (isFace && list && (n == "vertex_indices" || n == "vertex_index")) ilist = i;
        }
        if (isVertex) {
            if (ix < 0 || iy < 0 || iz < 0) throw InputError(FileLoc{label, el.line}, "vertex element lacks x, y or z");
            sawVertex = true;
        }
        if (isFace && ilist < 0) throw InputError(FileLoc{label, el.line}, "face element lacks a vertex_indices list");
        const bool hasNormals = inx >= 0 && iny >= 0 && inz >= 0;
        if (el.props.empty()) continue;   // nothing to read, however large the count
        for (size_t k = 0; k < el.count; ++k) {
            const std::string what = el.name + " " + std::to_string(k) + " of " + std::to_string(el.count);
            Vec3 p, n;
            for (int i = 0; i < int(el.props.size()); ++i) {
                const Property& pr = el.props[size_t(i)];
                if (pr.isList) {
                    const double cnt = binary ? bin.read(pr.countType, what.c_str()) : ascii.read(what.c_str());
                    const FileLoc countLoc = binary ? FileLoc{label} : ascii.tokenLoc();
                    if (!(cnt >= 0) || cnt != std::floor(cnt) || cnt > 1e6)
                        throw InputError(countLoc, "bad list length in " + what);
                    std::vector<uint32_t> idx;
                    for (size_t j = 0; j < size_t(cnt); ++j) {
                        const double v = binary ? bin.read(pr.type, what.c_str()) : ascii.read(what.c_str());
                        if (i == ilist) {
                            if (!(v >= 0) || v != std::floor(v) || v > 4294967295.0)
                                throw InputError(binary ? FileLoc{label} : ascii.tokenLoc(),
                                                 "bad vertex index " + std::to_string(v) + " in " + what);
                            idx.push_back(uint32_t(v));
                        }
                    }
                    if (i == ilist) {
                        if (idx.size() < 3)
                            throw InputError(binary ? FileLoc{label} : countLoc,
                                             what + " has " + std::to_string(idx.size()) + " vertices (need at least 3)");
                        mesh.faces.push_back(std::move(idx));
                        faceLocs.push_back(binary ? FileLoc{label} : countLoc);
                    }
                } else {
                    const double v = binary ? bin.read(pr.type, what.c_str()) : ascii.read(what.c_str());
                    if (binary && !std::isfinite(v)) throw InputError(FileLoc{label}, "non-finite value in " + what);
                    const float f = float(v);
                    if (i == ix) p.x = f; else if (i == iy) p.y = f; else if (i == iz) p.z = f;
                    else if (i == inx) n.x = f; else if (i == iny) n.y = f; else if (i == inz) n.z = f;
                }
            }
            if (isVertex) {
                mesh.positions.push_back(p);
                if (hasNormals) mesh.normals.push_back(n);
            }
        }
    }
    if (!sawVertex) throw InputError(FileLoc{label}, "no vertex element");
    for (size_t f = 0; f < mesh.faces.size(); ++f)
        for (uint32_t v : mesh.faces[f])
            if (v >= mesh.positions.size())
                throw InputError(faceLocs[f], "face " + std::to_string(f) + ": vertex index " + std::to_string(v) +
                                                  " out of range (" + std::to_string(mesh.positions.size()) +
                                                  " vertices)");
    return mesh;
}

}  // namespace rb

