// raybundle: global illumination by stochastic iteration [Szirmay-Kalos 1998].
// This file only dispatches to the subcommands; all rendering lives in the library.

#include "commands.h"

#include "rb/core/error.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <new>

int main(int argc, char** argv) {
    CLI::App app{"raybundle: physically based global illumination by stochastic iteration"};
    app.require_subcommand(1);
    // CLI11's own errors in the one-line form of every other error (before the
    // subcommands, which inherit it).
    app.failure_message([](const CLI::App*, const CLI::Error& e) {
        return std::string("raybundle: error: ") + e.what() + "\n";
    });
    rb::cli::RenderCommand render(app);
    rb::cli::InfoCommand info(app);
    rb::cli::CompareCommand compare(app);
    rb::cli::ConvergeCommand converge(app);
    rb::cli::PlotCommand plot(app);
    rb::cli::ConvertCommand convert(app);
    rb::cli::MergeCommand merge(app);
    render.invocation = merge.invocation = rb::cli::commandLineText(argc, argv);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::Success& e) {  // --help-method
        return app.exit(e);
    } catch (const rb::InputError& e) {  // a flag's callback, e.g. --help-method with an unknown method
        std::fprintf(stderr, "raybundle: %s\n", e.what());
        return rb::kInputErrorExitCode;
    } catch (const CLI::ParseError& e) {
        // Every user mistake exits with 2, CLI11's own codes included.
        app.exit(e);
        return rb::kInputErrorExitCode;
    }
    try {
        if (app.got_subcommand(render.app)) return render.run();
        if (app.got_subcommand(info.app)) return info.run();
        if (app.got_subcommand(compare.app)) return compare.run();
        if (app.got_subcommand(converge.app)) return converge.run();
        if (app.got_subcommand(plot.app)) return plot.run();
        if (app.got_subcommand(convert.app)) return convert.run();
        if (app.got_subcommand(merge.app)) return merge.run();
    } catch (const rb::InputError& e) {
        std::fprintf(stderr, "raybundle: %s\n", e.what());
        return rb::kInputErrorExitCode;
    } catch (const std::bad_alloc&) {
        // What the estimates before allocation (core/memory.h) did not foresee,
        // such as a scene file too large to read: a resource limit, not a bug.
        std::fprintf(stderr, "raybundle: error: out of memory; lower the resolution, --eye-samples, "
                             "--map-resolution or --patches, or read a smaller scene\n");
        return rb::kInputErrorExitCode;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "raybundle: internal error: %s\n", e.what());
        return 1;
    }
    return 1;
}
