#pragma once
// Helpers shared by the CLI's subcommands.

#include "rb/render/settings.h"
#include "rb/scene/loader.h"
#include "rb/transport/methods.h"

#include <CLI/CLI.hpp>

#include <string>

namespace rb::cli {

/// Scene-loading flags every subcommand that takes a SCENE accepts.
struct SceneFlags {
    std::string scene;
    std::string resolution;   ///< "WxH", empty = the camera's
    int patches = 0;
    double maxEdge = 0;
    double maxEdgeFraction = -1;  ///< < 0: the method's default
    bool splitContacts = true;
    void add(CLI::App& app);
    /// Validates the flags (InputError on bad values) and turns them into LoadOptions.
    LoadOptions loadOptions() const;
    /// The same with what the ray-bundle method asks of the scene when `bundle`
    /// (prepareBundleScene()) and the
    /// scene as modelled otherwise.
    LoadOptions loadOptionsFor(bool bundle) const;
};

/// Flags of the rendering methods and the run (seed, threads, burn-in),
/// shared by `render` and `converge`.
struct MethodFlags {
    RenderSettings settings;
    MethodOptions options;
    std::string engine = "exact", transfer = "two-way", eye = "phong", gather = "line", direct = "shadow",
                scheme = "normal";
    bool noNee = false;
    void add(CLI::App& app);
    /// Validates the flags (InputError on bad values) and fills options.
    void resolve();
};

/// Fails before rendering, not after an hour of it: the path must end in
/// `extension` and its folder must exist and be writable.
void checkOutputPath(const std::string& flag, const std::string& path, const std::string& extension);

/// Throws InputError "--flag: value is not a finite number >= lo" etc.
void requireFinite(const std::string& flag, double value, double lo);

}  // namespace rb::cli
