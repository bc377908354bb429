#pragma once
// An options struct's parameters, declared once next to the struct: each row
// binds a member to its ParameterSpec (name, range or choices, one-line doc).
// The struct's default member initializers stay the one source of defaults;
// the CLI's flags, `--help-method` and the checks all come from the rows.

#include "rb/core/check.h"
#include "rb/core/parameters.h"

#include <cstdio>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace rb {

template <class Options>
struct OptionRow {
    ParameterSpec spec;
    std::function<void(Options&, const ParameterValue&)> assign;
    std::function<std::string(const Options&)> show;
};

template <class Options>
using OptionTable = std::vector<OptionRow<Options>>;

/// An int, int64_t, float or double member in [lo, hi].
template <class Options, class T>
OptionRow<Options> numberOption(std::string name, T Options::*member, double lo, double hi, std::string doc) {
    static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>);
    // A float prints at float precision: 0.2, not 0.200000003.
    const auto show = [member](const Options& o) {
        if constexpr (std::is_integral_v<T>) return ParameterSpec::text(int64_t(o.*member));
        else if constexpr (std::is_same_v<T, float>) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.7g", double(o.*member));
            return std::string(buf);
        }
        else return ParameterSpec::text(double(o.*member));
    };
    ParameterSpec spec{std::move(name), std::is_integral_v<T> ? ParameterType::Int : ParameterType::Float, lo, hi,
                       {}, show(Options{}), std::move(doc)};
    return {std::move(spec),
            [member](Options& o, const ParameterValue& v) {
                if constexpr (std::is_integral_v<T>) o.*member = T(std::get<int64_t>(v));
                else o.*member = T(std::get<double>(v));
            },
            show};
}

/// A bool member, written on or off.
template <class Options>
OptionRow<Options> switchOption(std::string name, bool Options::*member, std::string doc) {
    ParameterSpec spec{std::move(name), ParameterType::Bool, 0, 0, {}, Options{}.*member ? "on" : "off",
                       std::move(doc)};
    return {std::move(spec), [member](Options& o, const ParameterValue& v) { o.*member = std::get<bool>(v); },
            [member](const Options& o) { return std::string(o.*member ? "on" : "off"); }};
}

/// A member of any type E with a fixed set of names (an enum, or a bool
/// with two names), the first name of `values` listed first.
template <class Options, class E>
OptionRow<Options> choiceOption(std::string name, E Options::*member, std::vector<std::pair<std::string, E>> values,
                                std::string doc) {
    ParameterSpec spec{std::move(name), ParameterType::String, 0, 0, {}, {}, std::move(doc)};
    for (const auto& [n, e] : values) {
        spec.choices.push_back(n);
        if (e == Options{}.*member) spec.defaultText = n;
    }
    return {std::move(spec),
            [member, values](Options& o, const ParameterValue& v) {
                for (const auto& [n, e] : values)
                    if (n == std::get<std::string>(v)) o.*member = e;
            },
            [member, values](const Options& o) {
                for (const auto& [n, e] : values)
                    if (e == o.*member) return n;
                return std::string("?");
            }};
}

/// A string member, any text.
template <class Options>
OptionRow<Options> textOption(std::string name, std::string Options::*member, std::string doc) {
    ParameterSpec spec{std::move(name), ParameterType::String, 0, 0, {}, Options{}.*member, std::move(doc)};
    return {std::move(spec), [member](Options& o, const ParameterValue& v) { o.*member = std::get<std::string>(v); },
            [member](const Options& o) { return o.*member; }};
}

/// `options` with every member whose parameter `set` has, each checked by
/// its spec (InputError at the value's origin); the others keep their value.
template <class Options>
Options readOptions(const OptionTable<Options>& table, const ParameterSet& set, Options options = {}) {
    for (const OptionRow<Options>& row : table)
        if (std::optional<ParameterValue> v = set.read(row.spec)) row.assign(options, *v);
    return options;
}

/// The spec of the row called `name` (which must exist).
template <class Options>
const ParameterSpec& specNamed(const OptionTable<Options>& table, const std::string& name) {
    for (const OptionRow<Options>& row : table)
        if (row.spec.name == name) return row.spec;
    RB_CHECK(false);
    return table.front().spec;
}

template <class Options>
std::vector<ParameterSpec> specsOf(const OptionTable<Options>& table) {
    std::vector<ParameterSpec> out;
    for (const OptionRow<Options>& row : table) out.push_back(row.spec);
    return out;
}

}  // namespace rb
