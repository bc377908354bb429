// Complex refractive indices of common metals as linear-RGB triples.
//
// Values: the RGB projections of measured spectral n, k data (Palik, "Handbook
// of Optical Constants of Solids", 1985, as distributed with Mitsuba 0.5's
// data/ior), in the form tabulated by Tungsten (src/core/bsdfs/ComplexIorData.hpp)
// and reused by many renderers (Nori, Yocto/GL). Exterior medium: vacuum/air.

#include "rb/bsdf/materials.h"

#include <array>

namespace rb {
namespace {

const std::array<ConductorPreset, 4>& presets() {
    static const std::array<ConductorPreset, 4> kPresets = {{
        {"gold", Rgb(0.1431189557f, 0.3749570432f, 1.4424785571f),
         Rgb(3.9831604247f, 2.3857207478f, 1.6032152899f)},
        {"silver", Rgb(0.1552646489f, 0.1167232965f, 0.1383806959f),
         Rgb(4.8283433224f, 3.1222459278f, 2.1469504455f)},
        {"copper", Rgb(0.2004376970f, 0.9240334304f, 1.1022119527f),
         Rgb(3.9129485033f, 2.4528477015f, 2.1421879552f)},
        {"aluminium", Rgb(1.6574599595f, 0.8803689579f, 0.5212287346f),
         Rgb(9.2238691996f, 6.2695232477f, 4.8370012281f)},
    }};
    return kPresets;
}

}  // namespace

std::optional<ConductorPreset> conductorPreset(const std::string& name) {
    for (const ConductorPreset& p : presets())
        if (p.name == name) return p;
    if (name == "aluminum") return presets()[3];  // US spelling
    return std::nullopt;
}

std::vector<std::string> conductorPresetNames() {
    std::vector<std::string> names;
    for (const ConductorPreset& p : presets()) names.push_back(p.name);
    return names;
}

}  // namespace rb
