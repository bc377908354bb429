#include "rb/bsdf/albedo_table.h"

#include "rb/core/check.h"
#include "rb/core/vec.h"

#include <algorithm>
#include <cmath>

namespace rb {

AlbedoTable::AlbedoTable(const std::function<Rgb(float)>& albedoAt) {
    for (int i = 0; i < kSize; ++i) {
        float x = float(i) / float(kSize - 1);
        float cosTheta = std::max(x * x * x, kMinCos);
        Rgb a = albedoAt(cosTheta);
        RB_CHECK(a.isFinite() && a.r >= 0 && a.g >= 0 && a.b >= 0);
        m_values[i] = a;
        m_max = std::max(m_max, a.maxComponent());
    }
}

Rgb integrateVndfSquare(int resRadial, int resAzimuth, float alpha, const std::function<Rgb(Vec2)>& f) {
    auto boundary = [&](int k) {
        if (k == resRadial) return 1.0;
        double theta = 0.5 * 3.14159265358979323846 * k / resRadial;
        double t2 = std::tan(theta) * std::tan(theta);
        double a2 = double(alpha) * double(alpha);
        return 0.5 * k / resRadial + 0.5 * t2 / (a2 + t2);
    };
    // Sum in double: many terms of similar size.
    double r = 0, g = 0, b = 0;
    double lo = boundary(0);
    for (int k = 0; k < resRadial; ++k) {
        double hi = boundary(k + 1);
        float ux = float(0.5 * (lo + hi));
        double w = (hi - lo) / resAzimuth;
        for (int j = 0; j < resAzimuth; ++j) {
            Rgb v = f(Vec2(ux, (float(j) + 0.5f) / float(resAzimuth)));
            r += w * double(v.r);
            g += w * double(v.g);
            b += w * double(v.b);
        }
        lo = hi;
    }
    return {float(r), float(g), float(b)};
}

}  // namespace rb
