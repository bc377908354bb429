#include "rb/scene/formats/pbrt_materials.h"

#include "rb/bsdf/materials.h"
#include "rb/core/text.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace rb::pbrt {

namespace {

// Named spectra of pbrt-v4 (src/pbrt/util/spectrum.cpp) that have an RGB
// conductor preset here; suffix "-eta" or "-k".
std::optional<std::pair<std::string, Rgb>> metalSpectrum(const std::string& spectrum, const std::string& suffix) {
    static const std::map<std::string, std::string> kMetals = {
        {"metal-Au", "gold"}, {"metal-Ag", "silver"}, {"metal-Cu", "copper"}, {"metal-Al", "aluminium"}};
    if (spectrum.size() <= suffix.size() || spectrum.compare(spectrum.size() - suffix.size(), suffix.size(), suffix) != 0)
        return std::nullopt;
    const auto it = kMetals.find(spectrum.substr(0, spectrum.size() - suffix.size()));
    if (it == kMetals.end()) return std::nullopt;
    const std::optional<ConductorPreset> preset = conductorPreset(it->second);
    if (!preset) return std::nullopt;
    return std::make_pair(it->second, suffix == "-eta" ? preset->eta : preset->k);
}

// pbrt-v4's glass spectra as one constant index: the value at 550 nm,
// interpolated in pbrt-v4's own tables (GlassBK7_eta[] ... in spectrum.cpp).
// pbrt-v4 renders them with dispersion; the average colour hardly differs.
const std::map<std::string, float>& glassSpectra() {
    static const std::map<std::string, float> kGlass = {
        {"glass-BK7", 1.5185f}, {"glass-BAF10", 1.6731f}, {"glass-FK51A", 1.4878f}, {"glass-LASF9", 1.8558f},
        {"glass-F5", 1.6771f},  {"glass-F10", 1.7336f},   {"glass-F11", 1.7911f}};
    return kGlass;
}

std::vector<std::string> keysOf(const std::map<std::string, float>& m) {
    std::vector<std::string> k;
    for (const auto& [name, v] : m) k.push_back(name);
    return k;
}

// The three numbers of an "rgb" parameter; negative components are errors,
// and so are components above 1 of a reflectance, as in pbrt-v4
// (ParameterDictionary::extractSpectrumArray in src/pbrt/paramdict.cpp).
Rgb rgbValue(const ParamList& p, const Param& q, bool albedo) {
    if (q.numbers.size() != 3) p.fail(q, "expected 3 values, got " + std::to_string(q.count()));
    const Rgb c(float(q.numbers[0]), float(q.numbers[1]), float(q.numbers[2]));
    for (int i = 0; i < 3; ++i) {
        if (c[i] < 0) p.fail(q, "component " + std::to_string(i + 1) + " is negative");
        if (albedo && c[i] > 1) p.fail(q, "component " + std::to_string(i + 1) + " is above 1 (a reflectance)");
    }
    return c;
}

// The parameter `name` of one of `types`; nullptr when absent, or a texture:
// textures are not supported, so the caller's default, with a warning.
const Param* untextured(ParamList& p, const std::string& name, const std::vector<std::string>& types) {
    const Param* q = p.get(name, types);
    if (q && q->type == "texture") {
        p.warnings().add(q->loc, p.context() + ": " + q->decl() + ": textures are not supported; using the default");
        return nullptr;
    }
    return q;
}

// A spectrum-valued parameter that must be RGB here (reflectance, L).
std::optional<Rgb> rgbParam(ParamList& p, const std::string& name, bool albedo) {
    const Param* q = untextured(p, name, {"rgb", "spectrum", "blackbody", "texture"});
    if (!q) return std::nullopt;
    if (q->type == "blackbody") p.fail(*q, "blackbody spectra are not supported (give \"rgb " + name + "\")");
    if (q->type == "spectrum") p.fail(*q, "spectra are not supported here (give \"rgb " + name + "\")");
    return rgbValue(p, *q, albedo);
}

float alpha(ParamList& p, bool warnSmooth) {
    const auto rough = [&](const std::string& name) -> std::optional<float> {
        const Param* q = untextured(p, name, {"float", "texture"});
        if (!q) return std::nullopt;
        const float v = float(p.single(*q).numbers[0]);
        if (v < 0) p.fail(*q, "is negative");
        return v;
    };
    const float r = rough("roughness").value_or(0.0f);
    const float u = rough("uroughness").value_or(r), v = rough("vroughness").value_or(r);
    // TrowbridgeReitzDistribution::RoughnessToAlpha (util/scattering.h): alpha = sqrt(roughness).
    const bool remap = p.oneBool("remaproughness", true);
    const float au = remap ? std::sqrt(u) : u, av = remap ? std::sqrt(v) : v;
    float a = au;
    if (au != av) {
        a = 0.5f * (au + av);
        p.warnings().add(p.loc(), p.context() + ": anisotropic roughness (alpha " + formatNumber(double(au)) + ", " +
                                      formatNumber(double(av)) + ") approximated by the isotropic mean " + formatNumber(double(a)));
    }
    // pbrt-v4 treats alpha < 1e-3 as perfectly smooth (EffectivelySmooth()); our
    // GGX clamps alpha to 1e-3 (kMinAlpha), nearly the same image.
    if (a < 1e-3f) {
        if (warnSmooth)
            p.warnings().add(p.loc(), p.context() + ": pbrt-v4 renders it perfectly smooth (alpha " + formatNumber(double(a)) +
                                          " < 1e-3); raybundle's GGX uses alpha 1e-3");
        a = 1e-3f;
    }
    if (a > 1) {
        p.warnings().add(p.loc(), p.context() + ": GGX alpha " + formatNumber(double(a)) + " clamped to 1");
        a = 1;
    }
    return a;
}

float dielectricEta(ParamList& p) {
    // DielectricMaterial::Create: "float eta" or a spectrum, default 1.5.
    const Param* q = p.get("eta", {"float", "spectrum", "rgb", "texture"});
    if (!q) return 1.5f;
    if (q->type == "float") {
        const float eta = float(p.single(*q).numbers[0]);
        if (!(eta > 0)) p.fail(*q, "must be positive");
        if (std::fabs(eta - 1.0f) <= 1e-4f) p.fail(*q, "an index of 1 (an invisible surface) is not supported");
        return eta;
    }
    if (q->type == "spectrum" && q->strings.size() == 1) {
        const auto it = glassSpectra().find(q->strings[0]);
        if (it == glassSpectra().end())
            p.fail(*q, "unknown glass spectrum \"" + q->strings[0] + "\" (known: " + joined(keysOf(glassSpectra())) + ")");
        return it->second;
    }
    p.fail(*q, "not supported (give \"float eta\" or a named glass spectrum)");
}

// ConductorMaterial::Create: eta and k, or a reflectance; copper by default.
void conductor(ParamList& p, MaterialDesc& d) {
    d.type = MaterialType::Conductor;
    const std::vector<std::string> kTypes = {"rgb", "spectrum", "blackbody", "texture"};
    const Param* eta = p.get("eta", kTypes);
    const Param* k = p.get("k", kTypes);
    const Param* refl = p.get("reflectance", kTypes);
    if (refl && (eta || k)) p.fail(*refl, "cannot be given with eta or k (pbrt-v4 rejects it too)");
    const ConductorPreset copper = *conductorPreset("copper");   // pbrt-v4's default: metal-Cu-eta/-k
    d.eta = copper.eta;
    d.k = copper.k;
    d.preset = "copper";
    if (refl) {
        // ConductorMaterial::GetBxDF (materials.h): eta = 1, k = 2 sqrt(r) / sqrt(1 - r),
        // r clamped to [0, 0.9999]: a conductor whose normal-incidence
        // reflectance is r. The same formula here, per RGB channel.
        if (const std::optional<Rgb> r = rgbParam(p, "reflectance", true)) {
            d.eta = Rgb(1.0f);
            for (int c = 0; c < 3; ++c) {
                const float rc = std::clamp((*r)[c], 0.0f, 0.9999f);
                d.k[c] = 2 * std::sqrt(rc) / std::sqrt(1 - rc);
            }
            d.preset.clear();
        }
    }
    std::string etaPreset = "copper", kPreset = "copper";
    const auto read = [&](const Param* q, const std::string& suffix, Rgb& out, std::string& preset) {
        if (!q) return;
        if (q->type == "texture") {
            p.warnings().add(q->loc, p.context() + ": " + q->decl() + ": textures are not supported; using copper's");
        } else if (q->type == "spectrum" && q->strings.size() == 1) {
            const auto metal = metalSpectrum(q->strings[0], suffix);
            if (!metal)
                p.fail(*q, "spectrum \"" + q->strings[0] + "\" has no RGB preset here (known: metal-Au" + suffix +
                               ", metal-Ag" + suffix + ", metal-Cu" + suffix + ", metal-Al" + suffix + ")");
            preset = metal->first;
            out = metal->second;
        } else if (q->type == "rgb") {
            out = rgbValue(p, *q, false);
            preset.clear();
        } else {
            p.fail(*q, "not supported (give a named metal spectrum or rgb)");
        }
    };
    read(eta, "-eta", d.eta, etaPreset);
    read(k, "-k", d.k, kPreset);
    if (eta || k) d.preset = etaPreset == kPreset ? etaPreset : "";
    for (int c = 0; c < 3; ++c)
        if (eta && !(d.eta[c] > 0)) p.fail(*eta, "component " + std::to_string(c + 1) + " must be positive");
    d.roughness = alpha(p, true);
}

// CoatedDiffuseMaterial is a diffuse base under a dielectric coat (a
// stochastic layered BSDF in pbrt-v4). Approximated by our energy-conserving
// Phong: ks = the coat's normal-incidence Fresnel reflectance
// ((eta-1)/(eta+1))^2 (0.04 for the default 1.5), kd = reflectance·(1 - ks),
// and the exponent of the Phong lobe as wide as a microfacet lobe of the
// coat's alpha, n = 2/alpha^2 - 2 (Walter et al. 2007, §5.2), capped at
// 10000 (pbrt's smooth coat: alpha -> 0).
void coatedDiffuse(ParamList& p, MaterialDesc& d) {
    d.type = MaterialType::Phong;
    const Rgb r = rgbParam(p, "reflectance", true).value_or(Rgb(0.5f));
    const float a = alpha(p, false);
    const float eta = dielectricEta(p);
    const float ks = ((eta - 1) / (eta + 1)) * ((eta - 1) / (eta + 1));
    d.ks = Rgb(ks);
    d.kd = r * (1 - ks);
    d.exponent = std::min(2 / (a * a) - 2, 10000.0f);
    for (const char* n : {"thickness", "albedo", "g", "maxdepth", "nsamples"})
        p.ignore(n, "the coating is approximated by a Phong lobe");
    p.warnings().add(p.loc(), p.context() + ": approximated by Phong (ks " + formatNumber(double(ks)) + ", kd = reflectance·" +
                                  formatNumber(double(1 - ks)) + ", exponent " + formatNumber(double(d.exponent)) + ")");
}

// "rgb L" (default: the illuminant, which is white 1 after pbrt-v4's
// photometric normalisation) and its "float scale", for both kinds of light.
std::pair<Rgb, float> radianceAndScale(ParamList& p) {
    const Rgb L = rgbParam(p, "L", false).value_or(Rgb(1.0f));
    const float scale = p.oneFloat("scale", 1);
    if (scale < 0) p.fail(*p.get("scale", {"float"}), "is negative");
    return {L, scale};
}

}  // namespace

MatDef makeMaterial(const std::string& type, ParamList& p, const std::string& name) {
    MatDef m;
    m.desc.name = name;
    m.desc.loc = p.loc();
    p.ignore("normalmap", "normal maps are not supported");
    p.ignore("displacement", "displacement is not supported");
    if (type == "interface" || type == "none" || type.empty()) {
        m.noSurface = true;
        return m;
    }
    MaterialDesc& d = m.desc;
    if (type == "diffuse") {
        d.type = MaterialType::Lambert;
        d.reflectance = rgbParam(p, "reflectance", true).value_or(Rgb(0.5f));
    } else if (type == "conductor") {
        conductor(p, d);
    } else if (type == "dielectric") {
        d.type = MaterialType::Dielectric;
        d.ior = dielectricEta(p);
        d.tint = Rgb(1.0f);
        d.roughness = alpha(p, true);
    } else if (type == "coateddiffuse") {
        coatedDiffuse(p, d);
    } else {
        p.failHere("unsupported material type \"" + type +
                   "\" (supported: diffuse, conductor, dielectric, coateddiffuse, interface)");
    }
    return m;
}

Rgb areaLightRadiance(const std::string& type, ParamList& p) {
    if (type != "diffuse") p.failHere("unsupported area light type (only \"diffuse\")");
    // DiffuseAreaLight::Create (lights.cpp) divides the spectrum by the
    // photometric value of the colour space's illuminant
    // (SpectrumToPhotometric takes only the illuminant part of an RGB
    // illuminant spectrum), so that "rgb L" [1 1 1] renders as RGB (1, 1, 1):
    // our emission is L·scale.
    const auto [L, scale] = radianceAndScale(p);
    if (const Param* q = p.get("twosided", {"bool"}); q && p.single(*q).bools[0])
        p.fail(*q, "two-sided emitters are not supported (our emitters are one-sided)");
    for (const char* name : {"filename", "power"})
        if (const Param* q = p.get(name, {"string", "float"})) p.fail(*q, "not supported");
    p.finish();
    return L * scale;
}

Rgb environmentRadiance(const std::string& type, ParamList& p) {
    if (type != "infinite")
        p.failHere("unsupported light type (only a uniform \"infinite\" light; use AreaLightSource for emitters)");
    // LightSource "infinite" (lights.cpp): L times scale, normalised as an
    // area light's; "illuminance" E rescales by E / pi.
    auto [L, scale] = radianceAndScale(p);
    if (const float e = p.oneFloat("illuminance", -1); e > 0) scale *= e / 3.14159265f;
    for (const char* name : {"filename", "portal"})
        if (const Param* q = p.get(name, {"string", "point3"})) p.fail(*q, "not supported (a uniform environment only)");
    p.finish();
    return L * scale;
}

}  // namespace rb::pbrt
