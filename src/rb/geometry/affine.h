#pragma once
// A general affine map x -> A x + t in double precision, for the importers
// whose files carry matrices (glTF node matrices and TRS, pbrt's transform
// stack). The JSON format's scale-rotate-translate is the narrower Transform
// in scene/shapes.h.

#include "rb/core/vec.h"

#include <cmath>
#include <optional>

namespace rb {

struct Affine {
    double a[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};   ///< rows of the linear part
    double t[3] = {0, 0, 0};

    static Affine translate(double x, double y, double z) {
        Affine m;
        m.t[0] = x, m.t[1] = y, m.t[2] = z;
        return m;
    }
    static Affine scale(double x, double y, double z) {
        Affine m;
        m.a[0][0] = x, m.a[1][1] = y, m.a[2][2] = z;
        return m;
    }
    /// Counter-clockwise by `degrees` about `axis` (right-handed; need not be unit).
    static std::optional<Affine> rotate(double degrees, double x, double y, double z) {
        const double len = std::sqrt(x * x + y * y + z * z);
        if (!(len > 0)) return std::nullopt;
        x /= len, y /= len, z /= len;
        const double th = degrees * M_PI / 180.0, s = std::sin(th), c = std::cos(th), C = 1 - c;
        Affine m;
        m.a[0][0] = x * x * C + c, m.a[0][1] = x * y * C - z * s, m.a[0][2] = x * z * C + y * s;
        m.a[1][0] = y * x * C + z * s, m.a[1][1] = y * y * C + c, m.a[1][2] = y * z * C - x * s;
        m.a[2][0] = z * x * C - y * s, m.a[2][1] = z * y * C + x * s, m.a[2][2] = z * z * C + c;
        return m;
    }
    /// A 4x4 matrix given column by column (m[col*4 + row]), the order in
    /// which pbrt files and glTF list it; its last row must be (0, 0, 0, 1)
    /// for the map to be affine, which the caller checks.
    static Affine fromColumns(const double* m) {
        Affine r;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) r.a[i][j] = m[j * 4 + i];
            r.t[i] = m[12 + i];
        }
        return r;
    }

    /// this ∘ o: first o, then this.
    Affine operator*(const Affine& o) const {
        Affine r;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) r.a[i][j] = a[i][0] * o.a[0][j] + a[i][1] * o.a[1][j] + a[i][2] * o.a[2][j];
            r.t[i] = a[i][0] * o.t[0] + a[i][1] * o.t[1] + a[i][2] * o.t[2] + t[i];
        }
        return r;
    }
    double determinant() const {
        return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
               a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    }
    /// nullopt when the linear part is singular (or not finite).
    std::optional<Affine> inverse() const {
        const double det = determinant();
        if (!(std::fabs(det) > 0) || !std::isfinite(det)) return std::nullopt;
        Affine r;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                // Cofactor of a[j][i], divided by the determinant.
                const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
                r.a[i][j] = (a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]) / det;
            }
        for (int i = 0; i < 3; ++i) r.t[i] = -(r.a[i][0] * t[0] + r.a[i][1] * t[1] + r.a[i][2] * t[2]);
        return r;
    }

    Vec3 point(Vec3 p) const {
        return {float(row(a[0], p) + t[0]), float(row(a[1], p) + t[1]), float(row(a[2], p) + t[2])};
    }
    Vec3 vector(Vec3 v) const { return {float(row(a[0], v)), float(row(a[1], v)), float(row(a[2], v))}; }
    /// A normal by the inverse transpose, through the cofactor matrix (which
    /// is det · A^-T, so a singular map still gives a direction), normalized.
    Vec3 normal(Vec3 n) const {
        double c[3][3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                const int r0 = (i + 1) % 3, r1 = (i + 2) % 3, c0 = (j + 1) % 3, c1 = (j + 2) % 3;
                c[i][j] = a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0];
            }
        const double s = determinant() < 0 ? -1 : 1, x = s * row(c[0], n), y = s * row(c[1], n), z = s * row(c[2], n);
        const double len = std::sqrt(x * x + y * y + z * z);
        return len > 0 ? Vec3(float(x / len), float(y / len), float(z / len)) : n;
    }

private:
    static double row(const double (&r)[3], Vec3 v) { return r[0] * double(v.x) + r[1] * double(v.y) + r[2] * double(v.z); }
};

}  // namespace rb
