#pragma once
// Helpers shared by the CLI's subcommands.

#include "rb/scene/loader.h"

#include <CLI/CLI.hpp>

#include <string>

namespace rb::cli {

/// Scene-loading flags every subcommand that takes a SCENE accepts.
struct SceneFlags {
    std::string scene;
    std::string resolution;   ///< "WxH", empty = the camera's
    int patches = 0;
    double maxEdge = 0;
    void add(CLI::App& app);
    /// Validates the flags (InputError on bad values) and turns them into LoadOptions.
    LoadOptions loadOptions() const;
};

/// Throws InputError "--flag: value is not a finite number >= lo" etc.
void requireFinite(const std::string& flag, double value, double lo);

}  // namespace rb::cli
