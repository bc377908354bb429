#pragma once
// Helpers shared by the CLI's subcommands.

#include "rb/render/settings.h"
#include "rb/scene/loader.h"
#include "rb/transport/methods.h"

#include <map>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace rb::cli {

/// Scene-loading flags every subcommand that takes a SCENE accepts.
struct SceneFlags {
    std::string scene;
    std::string resolution;   ///< "WxH", empty = the camera's
    int patches = 0;
    double maxEdge = 0;
    double maxEdgeFraction = -1;  ///< < 0: the method's default
    bool splitContacts = true;
    const CLI::App* m_app = nullptr;  ///< for which flags were given
    void add(CLI::App& app);
    /// Validates the flags (InputError on bad values) and turns them into LoadOptions.
    LoadOptions loadOptions() const;
    /// The same with what `method` asks of the scene (Method::prepareScene);
    /// an explicit --split-contacts wins.
    LoadOptions loadOptionsFor(const Method& method) const;
    /// Loads the scene and prints its reader's warnings to stderr, one line
    /// each (even with --quiet: they say the image may not be what the file meant).
    std::unique_ptr<Scene> load(const LoadOptions& options) const;
};

/// The run's and every method's parameters as flags --NAME, made from the
/// method table (transport/methods.h): a flag's help names the methods that
/// take it. What the user gave becomes a ParameterSet of command-line origin;
/// the method that runs checks it, and a flag no one reads is an error.
class ParameterFlags {
public:
    void add(CLI::App& app);
    /// The flags given on the command line, as text to be read by each spec.
    ParameterSet given() const;
    bool quiet = false;

private:
    const CLI::App* m_app = nullptr;
    std::map<std::string, std::string> m_text;  ///< name -> the flag's text (stable addresses for CLI11)
};


/// Whether `flag` ("--name") was on the command line of `app` (false without an app).
bool flagGiven(const CLI::App* app, const std::string& flag);

/// A scene reader's warnings on stderr, one "raybundle: " line each.
void printWarnings(const std::vector<std::string>& warnings);

/// Fails before rendering, not after an hour of it: the path must end in
/// `extension` and its folder must exist and be writable.
void checkOutputPath(const std::string& flag, const std::string& path, const std::string& extension);

/// Throws InputError "--flag: value is not a finite number >= lo" etc.
void requireFinite(const std::string& flag, double value, double lo);

/// argv as one line a shell would read back: arguments with anything but
/// [A-Za-z0-9_./:=,+-] in single quotes. Images carry it as their provenance.
std::string commandLineText(int argc, const char* const* argv);

}  // namespace rb::cli
