#include "rb/scene/formats/bpt_reader.h"

#include "rb/core/check.h"
#include "rb/core/error.h"

#include <array>
#include <charconv>
#include <cmath>

namespace rb {

namespace {

// Whitespace-separated numbers, '#' comments to the end of the line.
class Tokens {
public:
    Tokens(const std::string& label, const std::string& text) : m_label(label), m_text(text) {}
    double next(const std::string& what) {
        skip();
        if (m_pos >= m_text.size())
            throw InputError(FileLoc{m_label, m_lastLine > 0 ? m_lastLine : m_line}, "unexpected end of file reading " + what);
        const size_t start = m_pos;
        while (m_pos < m_text.size() && !std::isspace(static_cast<unsigned char>(m_text[m_pos])) && m_text[m_pos] != '#')
            ++m_pos;
        m_lastLine = m_line;
        m_lastCol = int(start - m_lineStart) + 1;
        double v = 0;
        const char* b = m_text.data() + start;
        if (*b == '+') ++b;
        const auto [e, ec] = std::from_chars(b, m_text.data() + m_pos, v);
        if (ec != std::errc() || e != m_text.data() + m_pos || !std::isfinite(float(v)))
            throw InputError(loc(), "\"" + m_text.substr(start, m_pos - start) + "\" is not a finite number (" + what + ")");
        return v;
    }
    FileLoc loc() const { return FileLoc{m_label, m_lastLine, m_lastCol}; }
    /// True when another number follows (comments and space skipped).
    bool more() {
        skip();
        return m_pos < m_text.size();
    }
    /// Where the next number starts (after more()).
    FileLoc here() const { return FileLoc{m_label, m_line, int(m_pos - m_lineStart) + 1}; }

private:
    void skip() {
        while (m_pos < m_text.size()) {
            const char c = m_text[m_pos];
            if (c == '#') {
                while (m_pos < m_text.size() && m_text[m_pos] != '\n') ++m_pos;
            } else if (c == '\n') {
                ++m_line;
                m_lineStart = ++m_pos;
            } else if (std::isspace(static_cast<unsigned char>(c))) {
                ++m_pos;
            } else {
                break;
            }
        }
    }
    const std::string& m_label;
    const std::string& m_text;
    size_t m_pos = 0, m_lineStart = 0;
    int m_line = 1, m_lastLine = 0, m_lastCol = 0;
};

using Control = std::array<Vec3, 16>;

// Cubic Bernstein basis and derivative at t.
void bernstein(float t, float b[4], float d[4]) {
    const float s = 1 - t;
    b[0] = s * s * s;
    b[1] = 3 * t * s * s;
    b[2] = 3 * t * t * s;
    b[3] = t * t * t;
    d[0] = -3 * s * s;
    d[1] = 3 * s * s - 6 * t * s;
    d[2] = 6 * t * s - 3 * t * t;
    d[3] = 3 * t * t;
}

struct SurfacePoint {
    Vec3 p, du, dv;
};

SurfacePoint evaluate(const Control& c, float u, float v) {
    float bu[4], du[4], bv[4], dv[4];
    bernstein(u, bu, du);
    bernstein(v, bv, dv);
    SurfacePoint s;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            const Vec3& q = c[size_t(4 * i + j)];
            s.p += q * (bu[i] * bv[j]);
            s.du += q * (du[i] * bv[j]);
            s.dv += q * (bu[i] * dv[j]);
        }
    return s;
}

}  // namespace

MeshDesc parseBpt(const std::string& label, const std::string& text, uint32_t material, int steps,
                  const std::string& name, bool flip) {
    RB_CHECK(steps >= 1);
    Tokens tok(label, text);
    const double count = tok.next("the patch count");
    if (count < 1 || count != std::floor(count) || count > 1e6)
        throw InputError(tok.loc(), "bad patch count " + std::to_string(count));
    MeshDesc mesh;
    mesh.name = name;
    for (int k = 0; k < int(count); ++k) {
        const std::string what = "patch " + std::to_string(k) + " of " + std::to_string(int(count));
        const double du = tok.next(what), dv = tok.next(what);
        if (du != 3 || dv != 3) throw InputError(tok.loc(), what + ": only bicubic patches (\"3 3\") are supported");
        Control c;
        for (Vec3& p : c)
            for (int a = 0; a < 3; ++a) p[a] = float(tok.next(what));
        // Grid of (steps+1)² points; the normal is du x dv, or, where that
        // vanishes (collapsed edges), the normal of a point nudged inward.
        const uint32_t base = uint32_t(mesh.positions.size());
        for (int i = 0; i <= steps; ++i)
            for (int j = 0; j <= steps; ++j) {
                const float u = float(i) / float(steps), v = float(j) / float(steps);
                const SurfacePoint s = evaluate(c, u, v);
                Vec3 n = cross(s.du, s.dv);
                if (!(length(n) > 1e-6f * (lengthSquared(s.du) + lengthSquared(s.dv)))) {
                    const SurfacePoint t = evaluate(c, 0.5f + (u - 0.5f) * 0.999f, 0.5f + (v - 0.5f) * 0.999f);
                    n = cross(t.du, t.dv);
                }
                mesh.positions.push_back(s.p);
                n = flip ? n : -n;
                mesh.normals.push_back(length(n) > 0 ? normalize(n) : Vec3(0, 0, 1));
            }
        auto at = [&](int i, int j) { return base + uint32_t(i * (steps + 1) + j); };
        for (int i = 0; i < steps; ++i)
            for (int j = 0; j < steps; ++j) {
                // Counter-clockwise about dv x du: the Newell teapot data (and the
                // SPD format it comes from) has du x dv pointing into the teapot,
                // so this makes its fronts face outward; `flip` reverses it.
                MeshDesc::Face f;
                f.v = {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)};
                if (flip) f.v = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
                f.n = f.v;
                f.material = material;
                mesh.faces.push_back(std::move(f));
            }
    }
    // A second patch after a count of 1 used to be dropped without a word.
    if (tok.more())
        throw InputError(tok.here(), "more data after the " + std::to_string(int(count)) +
                                         " patches the file declares (is the count wrong?)");
    return mesh;
}

}  // namespace rb
