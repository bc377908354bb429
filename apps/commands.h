#pragma once
// The CLI's subcommands. Each registers its flags in the constructor and does
// its work in run(), which may throw rb::InputError (exit code 2).

#include "cli_util.h"

#include "rb/render/settings.h"
#include "rb/transport/methods.h"

#include <CLI/CLI.hpp>

namespace rb::cli {

struct RenderCommand {
    explicit RenderCommand(CLI::App& parent);
    int run();
    CLI::App* app;
    SceneFlags sceneFlags;
    RenderSettings settings;
    MethodOptions methodOptions;
    int64_t spp = 0;
    std::string output, png;
    double exposure = 0;
    std::string engine = "exact", transfer = "two-way", eye = "phong";
    bool noNee = false;
};

struct InfoCommand {
    explicit InfoCommand(CLI::App& parent);
    int run();
    CLI::App* app;
    SceneFlags sceneFlags;
};

struct CompareCommand {
    explicit CompareCommand(CLI::App& parent);
    int run();
    CLI::App* app;
    std::string test, reference;
};

}  // namespace rb::cli
