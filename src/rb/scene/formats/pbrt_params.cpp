#include "rb/scene/formats/pbrt_params.h"

#include "rb/core/text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace rb::pbrt {

void checkFloat(const PbrtToken& t, const std::string& context) {
    if (!(std::fabs(t.number) <= double(std::numeric_limits<float>::max())))
        throw InputError(t.loc, context + ": " + t.text + " is out of range for a 32-bit float");
}

namespace {

void addValue(const std::string& context, Param& p, const PbrtToken& v) {
    const auto bad = [&](const std::string& what) {
        throw InputError(v.loc, context + ": " + p.decl() + ": expected " + what + ", got " + describeToken(v));
    };
    using K = PbrtToken::Kind;
    if (p.type == "bool") {
        // pbrt-v4 writes true/false bare; pbrt-v3's quoted "true" is read as well.
        if ((v.kind != K::Identifier && v.kind != K::String) || (v.text != "true" && v.text != "false"))
            bad("true or false");
        p.bools.push_back(v.text == "true");
    } else if (p.type == "string" || p.type == "texture") {
        if (v.kind != K::String) bad("a quoted string");
        p.strings.push_back(v.text);
    } else if (p.type == "spectrum" && v.kind == K::String) {
        if (!p.numbers.empty()) bad("a number");
        p.strings.push_back(v.text);
    } else {
        if (v.kind != K::Number || !p.strings.empty()) bad("a number");
        checkFloat(v, context + ": " + p.decl());
        if (p.type == "integer") {
            // pbrt-v4's parseInt(): digits only, within 32 bits.
            long long x = 0;
            const char* b = v.text.data() + (v.text[0] == '+' ? 1 : 0);
            const auto [e, ec] = std::from_chars(b, v.text.data() + v.text.size(), x);
            if (ec != std::errc() || e != v.text.data() + v.text.size() || x > std::numeric_limits<int>::max() ||
                x < std::numeric_limits<int>::min())
                bad("a 32-bit integer");
        }
        p.numbers.push_back(v.number);
        p.numberLocs.push_back(v.loc);
    }
}

}  // namespace

std::vector<Param> readParams(PbrtTokenStream& tokens, const std::string& context) {
    static const std::set<std::string> kTypes = {"integer", "float",  "point2",  "vector2", "point3",   "vector3", "normal",
                                                 "bool",    "string", "texture", "rgb",     "spectrum", "blackbody"};
    std::vector<Param> out;
    while (tokens.peek() && tokens.peek()->kind == PbrtToken::Kind::String) {
        const PbrtToken decl = *tokens.next();
        std::vector<std::string> words;
        for (size_t i = 0; i < decl.text.size();) {
            while (i < decl.text.size() && (decl.text[i] == ' ' || decl.text[i] == '\t')) ++i;
            const size_t s = i;
            while (i < decl.text.size() && decl.text[i] != ' ' && decl.text[i] != '\t') ++i;
            if (i > s) words.push_back(decl.text.substr(s, i - s));
        }
        if (words.size() != 2)
            throw InputError(decl.loc, context + ": \"" + decl.text + "\" is not a parameter declaration (\"type name\")");
        Param p;
        p.loc = decl.loc;
        p.type = words[0] == "normal3" ? "normal" : words[0];
        p.name = words[1];
        if (!kTypes.count(p.type)) {
            // pbrt-v3's names, which pbrt-v4 only reads with --upgrade.
            static const std::map<std::string, std::string> kOld = {{"point", "point3"}, {"vector", "vector3"}, {"color", "rgb"}};
            const auto old = kOld.find(p.type);
            throw InputError(decl.loc, context + ": " + p.decl() + ": unknown parameter type \"" + p.type + "\"" +
                                           (old != kOld.end() ? " (pbrt-v3; pbrt-v4 calls it \"" + old->second + "\")" : ""));
        }
        for (const Param& q : out)
            if (q.name == p.name) throw InputError(decl.loc, context + ": " + p.decl() + ": parameter given twice");
        std::optional<PbrtToken> v = tokens.next();
        if (v && v->kind == PbrtToken::Kind::OpenBracket) {
            const FileLoc open = v->loc;
            while (true) {
                v = tokens.next();
                if (v && v->kind == PbrtToken::Kind::CloseBracket) break;
                const bool value = v && (v->kind == PbrtToken::Kind::Number || v->kind == PbrtToken::Kind::String ||
                                         v->text == "true" || v->text == "false");
                if (!value)
                    throw InputError(open, context + ": " + p.decl() + ": [ is not closed: expected a value or ], got " +
                                               describeToken(v) +
                                               (v ? " at " + std::to_string(v->loc.line) + ":" + std::to_string(v->loc.col) : ""));
                addValue(context, p, *v);
            }
        } else {
            if (!v) throw InputError(decl.loc, context + ": " + p.decl() + ": no value before the end of the file");
            addValue(context, p, *v);
        }
        out.push_back(std::move(p));
    }
    return out;
}

void ParamList::fail(const Param& p, const std::string& message) const {
    throw InputError(p.loc, m_context + ": " + p.decl() + ": " + message);
}

void ParamList::failHere(const std::string& message) const { throw InputError(m_loc, m_context + ": " + message); }

const Param* ParamList::get(const std::string& name, const std::vector<std::string>& types) {
    for (Param& p : m_params) {
        if (p.name != name) continue;
        p.used = true;
        if (std::find(types.begin(), types.end(), p.type) == types.end())
            fail(p, "expected type " + joined(types, " or ") + " for \"" + name + "\"");
        return &p;
    }
    return nullptr;
}

bool ParamList::has(const std::string& name) const {
    return std::any_of(m_params.begin(), m_params.end(), [&](const Param& p) { return p.name == name; });
}

const Param& ParamList::single(const Param& p) const {
    if (p.count() != 1) fail(p, "expected 1 value, got " + std::to_string(p.count()));
    return p;
}

std::optional<float> ParamList::optFloat(const std::string& name) {
    const Param* p = get(name, {"float"});
    if (!p) return std::nullopt;
    return float(single(*p).numbers[0]);
}

bool ParamList::oneBool(const std::string& name, bool def) {
    const Param* p = get(name, {"bool"});
    return p ? bool(single(*p).bools[0]) : def;
}

std::optional<std::string> ParamList::optString(const std::string& name) {
    const Param* p = get(name, {"string"});
    if (!p) return std::nullopt;
    return single(*p).strings[0];
}

std::vector<double> ParamList::numbers(const std::string& name, const std::string& type, size_t perItem) {
    const Param* p = get(name, {type});
    if (!p) return {};
    if (p->numbers.empty() || p->numbers.size() % perItem != 0)
        fail(*p, "expected a non-zero multiple of " + std::to_string(perItem) + " values, got " +
                     std::to_string(p->numbers.size()));
    return p->numbers;
}

void ParamList::ignore(const std::string& name, const std::string& why) {
    for (Param& p : m_params)
        if (p.name == name) {
            p.used = true;
            m_warnings.add(p.loc, m_context + ": " + p.decl() + " ignored (" + why + ")");
        }
}

void ParamList::ignoreSilently(const std::string& name) {
    for (Param& p : m_params)
        if (p.name == name) p.used = true;
}

void ParamList::finish() const {
    for (const Param& p : m_params)
        if (!p.used) fail(p, "unknown parameter");
}

}  // namespace rb::pbrt
