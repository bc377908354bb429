#pragma once
// How the iterations of stochastic iteration are combined [SK98 §2.1;
// docs/algorithms.md]: a concept of the transport, shared by the methods that
// iterate (bundle, light), with its two parameters declared once here.

#include "rb/core/option_table.h"

#include <string>

namespace rb {

/// Normal: L_n = Le + T*_n L_{n-1}, the image is the average of the n estimates.
/// Semi: the radiance carried on is itself the running average (bundle, diffuse
///   scenes only: semi_iteration.h).
/// DStep: walks of D iterations; Le enters only at a walk's start [SK98 eq. 23].
enum class IterationScheme { Normal, Semi, DStep };

/// What a method reads of the scheme: the scheme and D.
struct SchemeChoice {
    IterationScheme scheme = IterationScheme::Normal;
    int walkLength = 8;  ///< D of DStep (D = 1 is normal iteration)
};

/// The rows of an options struct O with a scheme and a D member: the names,
/// choices and docs live here once.
template <class O>
OptionRow<O> schemeRow(IterationScheme O::*member) {
    return choiceOption<O>("scheme", member,
                           {{"normal", IterationScheme::Normal},
                            {"semi", IterationScheme::Semi},
                            {"dstep", IterationScheme::DStep}},
                           "iteration scheme: normal, semi (diffuse scenes only) or dstep");
}
template <class O>
OptionRow<O> walkLengthRow(int O::*member) {
    return numberOption<O>("walk-length", member, 1, 1000000, "D of --scheme dstep");
}

inline const OptionTable<SchemeChoice>& schemeParameters() {
    static const OptionTable<SchemeChoice> table = {schemeRow<SchemeChoice>(&SchemeChoice::scheme),
                                                    walkLengthRow<SchemeChoice>(&SchemeChoice::walkLength)};
    return table;
}

/// "normal", "semi" or "dstep"; ParameterError("scheme") naming the valid ones otherwise.
IterationScheme parseScheme(const std::string& name);
std::string schemeName(IterationScheme scheme);

}  // namespace rb
