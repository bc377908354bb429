#pragma once
// The CLI's subcommands. Each registers its flags in its constructor (all in
// command_line.cpp, the one file that compiles CLI11) and does
// its work in run(), which may throw rb::InputError (exit code 2).

#include "checkpoint_flags.h"
#include "cli_util.h"

namespace rb::cli {

struct RenderCommand {
    explicit RenderCommand(CLI::App& parent);
    int run();
    CLI::App* app;
    SceneFlags sceneFlags;
    ParameterFlags parameterFlags;
    int64_t spp = 0, writeEveryIterations = 0;
    double writeEverySeconds = 0;
    std::string output, png;
    double exposure = 0;
    std::string displayServer;  ///< HOST:PORT of a tev viewer; empty: none
    CheckpointFlags checkpointFlags;
    std::string invocation;     ///< the whole command, for the image's provenance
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
    int blocks = 0;  ///< 0: no block errors
    std::string errorImage;  ///< empty: none written
    std::string errorMode = "absolute";  ///< or "signed"
    bool json = false;
};

struct ConvergeCommand {
    explicit ConvergeCommand(CLI::App& parent);
    int run();
    CLI::App* app;
    SceneFlags sceneFlags;
    ParameterFlags parameterFlags;
    std::string sequences = "pcg";
    std::string schemes;  ///< empty: --scheme alone
    static constexpr int64_t kDefaultIterations = 1000;
    int64_t referenceIterations = 0;
    std::string reference, prefix = "converge";
};

struct ConvertCommand {
    explicit ConvertCommand(CLI::App& parent);
    int run();
    CLI::App* app;
    std::string scene, output;
};

struct MergeCommand {
    explicit MergeCommand(CLI::App& parent);
    int run();
    CLI::App* app;
    std::vector<std::string> inputs;
    std::string output;
    bool quiet = false;
    std::string invocation;  ///< the whole command, for the merged image's provenance
};

struct PlotCommand {
    explicit PlotCommand(CLI::App& parent);
    int run();
    CLI::App* app;
    std::string csv, output, title;
    std::string xColumn = "seconds", yColumn = "relative_l1", groupColumn = "sequence";
};

/// The whole command line: parses it, runs the subcommand and returns the
/// process's exit code (2 for every user mistake, CLI11's own included).
int runCommandLine(int argc, char** argv);

}  // namespace rb::cli
