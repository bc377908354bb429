#pragma once
// Named, typed parameters with the place each value came from: a CLI flag, a
// line of a scene file's `render` block, a Python keyword or a checkpoint.
// Methods read theirs through a ParameterSpec, which checks the type and the
// range; what nobody read is an error at its origin (reportUnused), as in
// pbrt-v4's ParameterDictionary. docs/architecture.md follows one through.

#include "rb/core/error.h"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace rb {

/// Where a value came from; errors name it the way its author wrote it.
struct ParameterOrigin {
    enum class Kind { CommandLine, SceneFile, Keyword, Checkpoint } kind = Kind::CommandLine;
    FileLoc loc;  ///< SceneFile and Checkpoint: the file (and line) of the value
    static ParameterOrigin commandLine() { return {}; }
    static ParameterOrigin sceneFile(FileLoc loc) { return {Kind::SceneFile, std::move(loc)}; }
    static ParameterOrigin keyword() { return {Kind::Keyword, {}}; }
    static ParameterOrigin checkpoint(FileLoc loc) { return {Kind::Checkpoint, std::move(loc)}; }
    /// How its author spelled `name`: "--gather-radius", "render.gather-radius",
    /// "gather_radius" (a Python keyword).
    std::string field(const std::string& name) const;
};

using ParameterValue = std::variant<bool, int64_t, double, std::string>;

/// A bad parameter value found by the component that uses it, named by the
/// parameter: whoever holds the ParameterSet (ParameterSet::rethrow) turns it
/// into an InputError at the value's origin, so a library message never
/// speaks of CLI flags. what() alone reads "<parameter>: <problem>".
class ParameterError : public InputError {
public:
    ParameterError(std::string parameter, const std::string& problem)
        : InputError(parameter + ": " + problem), m_parameter(std::move(parameter)), m_problem(problem) {}
    const std::string& parameter() const { return m_parameter; }
    const std::string& problem() const { return m_problem; }

private:
    std::string m_parameter, m_problem;
};

enum class ParameterType { Bool, Int, Float, String };

/// A parameter as its owner declares it: the registry lists these for the
/// CLI's flags and `--help-method`, and reads values through them.
struct ParameterSpec {
    std::string name;  ///< kebab-case; the CLI flag is "--" + name
    ParameterType type = ParameterType::Float;
    double lo = -std::numeric_limits<double>::infinity();  ///< Int, Float: allowed range
    double hi = std::numeric_limits<double>::infinity();
    std::vector<std::string> choices;  ///< String: the valid values (empty: any)
    std::string defaultText;           ///< as `--help-method` shows it
    std::string doc;                   ///< one line
    /// "0.5", "on", "exact" — for messages and `toJson`.
    static std::string text(const ParameterValue& v);
    /// What a value looks like, for help: "exact|painter", "INT", "FLOAT", "on|off", "TEXT".
    std::string valueName() const;
};

class ParameterSet {
public:
    /// Adds `name`, replacing a value given before (the later source wins).
    void set(const std::string& name, ParameterValue value, ParameterOrigin origin);
    /// Adds every entry of `lower` that this set does not have: a source of
    /// lower priority, such as the scene's `render` block under the CLI.
    void addMissing(const ParameterSet& lower);
    void erase(const std::string& name) { m_entries.erase(name); }
    bool has(const std::string& name) const { return m_entries.count(name) > 0; }
    bool empty() const { return m_entries.empty(); }
    std::vector<std::string> names() const;
    const ParameterOrigin* origin(const std::string& name) const;

    /// The value of spec.name converted to the spec's type and checked against
    /// its range and choices, or nullopt when absent; marks it read. A value
    /// that does not fit throws InputError at its origin.
    std::optional<ParameterValue> read(const ParameterSpec& spec) const;
    /// Marks `name` read without a spec (a parameter another component checks).
    void markRead(const std::string& name) const;
    /// InputError at the origin of `name`: "<field>: <what>" ("<name>: <what>"
    /// when the set does not have it).
    [[noreturn]] void fail(const std::string& name, const std::string& what) const;
    /// fail() for a ParameterError thrown by a component.
    [[noreturn]] void rethrow(const ParameterError& e) const { fail(e.parameter(), e.problem()); }
    /// InputError for the first entry that no read() or markRead() asked for:
    /// "<field>: <why(name)>", e.g. "not a parameter of method path".
    void reportUnused(const std::function<std::string(const std::string& name)>& why) const;

    /// {"name": value, ...}, and back (every origin `origin`), so that a
    /// checkpoint or a provenance header can carry the set.
    nlohmann::json toJson() const;
    static ParameterSet fromJson(const nlohmann::json& object, const ParameterOrigin& origin);
    /// One JSON value as a parameter value: a bool, an integer, a number or a
    /// string; nullopt for anything else (the caller says where).
    static std::optional<ParameterValue> valueFromJson(const nlohmann::json& v);

private:
    struct Entry {
        ParameterValue value;
        ParameterOrigin origin;
        mutable bool read = false;
    };
    std::map<std::string, Entry> m_entries;
};

}  // namespace rb
