#include "rb/core/parameters.h"
#include "rb/core/text.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rb {

namespace {

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string rangeText(const ParameterSpec& s) {
    // An integer's bounds print in full: 4611686018427387904, not 4.6e+18.
    const auto bound = [&](double v) { return s.type == ParameterType::Int ? std::to_string(int64_t(v)) : number(v); };
    const bool lo = std::isfinite(s.lo), hi = std::isfinite(s.hi);
    if (lo && hi) return "in [" + bound(s.lo) + ", " + bound(s.hi) + "]";
    if (lo) return ">= " + bound(s.lo);
    if (hi) return "<= " + bound(s.hi);
    return "";
}

// The value as a double, from a number or from text that is one number and
// nothing else; nullopt otherwise.
std::optional<double> asNumber(const ParameterValue& v) {
    if (const auto* i = std::get_if<int64_t>(&v)) return double(*i);
    if (const auto* d = std::get_if<double>(&v)) return *d;
    if (const auto* s = std::get_if<std::string>(&v)) {
        if (s->empty()) return std::nullopt;
        char* end = nullptr;
        double d = std::strtod(s->c_str(), &end);
        if (end != s->c_str() + s->size()) return std::nullopt;
        return d;
    }
    return std::nullopt;
}

}  // namespace

std::string ParameterOrigin::field(const std::string& name) const {
    switch (kind) {
        case Kind::CommandLine: return "--" + name;
        case Kind::SceneFile: return "render." + name;
        case Kind::Keyword: {
            std::string k = name;
            for (char& c : k) c = c == '-' ? '_' : c;
            return k;
        }
        case Kind::Checkpoint: return name;
    }
    return name;
}

std::string ParameterSpec::valueName() const {
    if (!choices.empty()) return joined(choices, "|");
    switch (type) {
        case ParameterType::Int: return "INT";
        case ParameterType::Float: return "FLOAT";
        case ParameterType::Bool: return "on|off";
        case ParameterType::String: return "TEXT";
    }
    return "TEXT";
}

std::string ParameterSpec::text(const ParameterValue& v) {
    if (const auto* b = std::get_if<bool>(&v)) return *b ? "on" : "off";
    if (const auto* i = std::get_if<int64_t>(&v)) return std::to_string(*i);
    if (const auto* d = std::get_if<double>(&v)) return number(*d);
    return std::get<std::string>(v);
}

void ParameterSet::set(const std::string& name, ParameterValue value, ParameterOrigin origin) {
    m_entries[name] = Entry{std::move(value), std::move(origin)};
}

void ParameterSet::addMissing(const ParameterSet& lower) {
    for (const auto& [name, e] : lower.m_entries)
        if (!has(name)) m_entries.emplace(name, Entry{e.value, e.origin});
}

std::vector<std::string> ParameterSet::names() const {
    std::vector<std::string> out;
    for (const auto& [name, e] : m_entries) out.push_back(name);
    return out;
}

const ParameterOrigin* ParameterSet::origin(const std::string& name) const {
    auto it = m_entries.find(name);
    return it == m_entries.end() ? nullptr : &it->second.origin;
}

void ParameterSet::fail(const std::string& name, const std::string& what) const {
    auto it = m_entries.find(name);
    if (it == m_entries.end()) throw InputError(name + ": " + what);
    const ParameterOrigin& o = it->second.origin;
    throw InputError(o.loc, o.field(name) + ": " + what);
}

void ParameterSet::markRead(const std::string& name) const {
    auto it = m_entries.find(name);
    if (it != m_entries.end()) it->second.read = true;
}

std::optional<ParameterValue> ParameterSet::read(const ParameterSpec& spec) const {
    auto it = m_entries.find(spec.name);
    if (it == m_entries.end()) return std::nullopt;
    it->second.read = true;
    const ParameterValue& v = it->second.value;
    const std::string given = ParameterSpec::text(v);
    switch (spec.type) {
        case ParameterType::Bool: {
            if (const auto* b = std::get_if<bool>(&v)) return *b;
            if (given == "on" || given == "true" || given == "1") return true;
            if (given == "off" || given == "false" || given == "0") return false;
            fail(spec.name, "expected on or off, got \"" + given + "\"");
        }
        case ParameterType::Int: {
            int64_t i = 0;
            bool integral = false;
            if (const auto* exact = std::get_if<int64_t>(&v)) {
                i = *exact;
                integral = true;
            } else if (const auto* d = std::get_if<double>(&v)) {
                integral = std::isfinite(*d) && std::floor(*d) == *d && std::fabs(*d) < 0x1p62;
                if (integral) i = int64_t(*d);
            } else if (const auto* s = std::get_if<std::string>(&v)) {
                // The text must be the integer itself: "3", not "3.0", "0x3" or "1e9".
                const auto [end, ec] = std::from_chars(s->data(), s->data() + s->size(), i);
                integral = !s->empty() && ec == std::errc() && end == s->data() + s->size();
            }
            if (!integral) fail(spec.name, "\"" + given + "\" is not an integer");
            if (double(i) < spec.lo || double(i) > spec.hi) fail(spec.name, "must be " + rangeText(spec) + ", got " + given);
            return i;
        }
        case ParameterType::Float: {
            std::optional<double> d = asNumber(v);
            if (!d) fail(spec.name, "\"" + given + "\" is not a number");
            if (!std::isfinite(*d)) fail(spec.name, given + " is not a finite number");
            if (*d < spec.lo || *d > spec.hi) fail(spec.name, "must be " + rangeText(spec) + ", got " + given);
            return *d;
        }
        case ParameterType::String: {
            const auto* s = std::get_if<std::string>(&v);
            if (!s) fail(spec.name, "expected text, got " + given);
            if (!spec.choices.empty()) {
                bool known = false;
                for (const std::string& c : spec.choices) known = known || c == *s;
                if (!known) fail(spec.name, "unknown value \"" + *s + "\" (available: " + joined(spec.choices) + ")");
            }
            return *s;
        }
    }
    return std::nullopt;
}

void ParameterSet::reportUnused(const std::function<std::string(const std::string&)>& why) const {
    for (const auto& [name, e] : m_entries)
        if (!e.read) fail(name, why(name));
}

nlohmann::json ParameterSet::toJson() const {
    nlohmann::json out = nlohmann::json::object();
    // Not a structured binding: clang 15 (the fuzz build's) cannot capture one.
    for (const auto& entry : m_entries) std::visit([&](const auto& x) { out[entry.first] = x; }, entry.second.value);
    return out;
}

ParameterSet ParameterSet::fromJson(const nlohmann::json& object, const ParameterOrigin& origin) {
    ParameterSet set;
    if (!object.is_object()) throw InputError(origin.loc, "parameters: expected a JSON object");
    for (const auto& [name, v] : object.items()) {
        std::optional<ParameterValue> value = valueFromJson(v);
        if (!value) throw InputError(origin.loc, origin.field(name) + ": expected a number, a string or true/false");
        set.set(name, std::move(*value), origin);
    }
    return set;
}

std::optional<ParameterValue> ParameterSet::valueFromJson(const nlohmann::json& v) {
    if (v.is_boolean()) return v.get<bool>();
    if (v.is_number_integer()) return v.get<int64_t>();
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) return v.get<std::string>();
    return std::nullopt;
}

}  // namespace rb
