#pragma once
// Parameter lists of the pbrt-v4 format, "type name" value-or-[values], read
// and checked as pbrt-v4's parser and ParameterDictionary do
// (src/pbrt/parser.cpp, paramdict.cpp): typed look-ups, value counts, and
// every parameter must be used. Shared by the parts of the pbrt reader
// (pbrt_scene.cpp, pbrt_materials.cpp, pbrt_shapes.cpp).

#include "rb/core/error.h"
#include "rb/core/text.h"
#include "rb/scene/formats/pbrt_tokenizer.h"

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace rb::pbrt {

/// Numbers must be finite as 32-bit floats, as pbrt-v4's are (Float = float).
void checkFloat(const PbrtToken& t, const std::string& context);

struct Param {
    std::string type, name;
    FileLoc loc;                      ///< of the "type name" string
    std::vector<double> numbers;
    std::vector<FileLoc> numberLocs;
    std::vector<std::string> strings;
    std::vector<bool> bools;
    bool used = false;
    std::string decl() const { return "\"" + type + " " + name + "\""; }
    size_t count() const { return numbers.size() + strings.size() + bools.size(); }
};

/// The parameters after a directive, up to the next token that is not a
/// quoted declaration. `context` ("Shape \"sphere\"") starts each message.
std::vector<Param> readParams(PbrtTokenStream& tokens, const std::string& context);

/// Warnings into SceneDesc::warnings, as "file:line:col: warning: ...".
class Warnings {
public:
    explicit Warnings(std::vector<std::string>& out) : m_out(out) {}
    void add(const FileLoc& loc, const std::string& message) { m_out.push_back(loc.str() + ": warning: " + message); }
    /// Only the first time `key` is seen.
    void once(const std::string& key, const FileLoc& loc, const std::string& message) {
        if (m_keys.insert(key).second) add(loc, message);
    }

private:
    std::vector<std::string>& m_out;
    std::set<std::string> m_keys;
};

/// One directive's parameters. Errors are InputErrors at the parameter
/// ("Shape \"sphere\": \"float radius\": ...") or at the directive (failHere).
class ParamList {
public:
    ParamList(std::string context, std::vector<Param> params, FileLoc loc, Warnings& warnings)
        : m_context(std::move(context)), m_params(std::move(params)), m_loc(std::move(loc)), m_warnings(warnings) {}

    const std::string& context() const { return m_context; }
    const FileLoc& loc() const { return m_loc; }
    Warnings& warnings() { return m_warnings; }

    [[noreturn]] void fail(const Param& p, const std::string& message) const;
    [[noreturn]] void failHere(const std::string& message) const;

    /// The parameter called `name`, marked used; its type must be one of `types`.
    const Param* get(const std::string& name, const std::vector<std::string>& types);
    bool has(const std::string& name) const;
    const Param& single(const Param& p) const;
    std::optional<float> optFloat(const std::string& name);
    float oneFloat(const std::string& name, float def) { return optFloat(name).value_or(def); }
    bool oneBool(const std::string& name, bool def);
    std::optional<std::string> optString(const std::string& name);
    /// All values of an array parameter of `type`, `perItem` numbers per item.
    std::vector<double> numbers(const std::string& name, const std::string& type, size_t perItem);
    /// A parameter that pbrt-v4 knows and that does not change our image: a warning if present.
    void ignore(const std::string& name, const std::string& why);
    void ignoreSilently(const std::string& name);
    /// Every parameter must have been looked up: pbrt-v4 rejects unused ones too.
    void finish() const;

private:
    std::string m_context;
    std::vector<Param> m_params;
    FileLoc m_loc;
    Warnings& m_warnings;
};

}  // namespace rb::pbrt
