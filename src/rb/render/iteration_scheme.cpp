#include "rb/render/iteration_scheme.h"

namespace rb {

IterationScheme parseScheme(const std::string& name) {
    if (name == "normal") return IterationScheme::Normal;
    if (name == "semi") return IterationScheme::Semi;
    if (name == "dstep") return IterationScheme::DStep;
    throw ParameterError("scheme", "unknown scheme \"" + name + "\" (available: normal, semi, dstep)");
}

std::string schemeName(IterationScheme scheme) {
    switch (scheme) {
        case IterationScheme::Normal: return "normal";
        case IterationScheme::Semi: return "semi";
        case IterationScheme::DStep: return "dstep";
    }
    return "?";
}

}  // namespace rb
