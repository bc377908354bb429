// Every subcommand's flags, registered with CLI11, and the parse of the
// command line. They live in this one translation unit because CLI11 2.1 is
// header-only: each file that includes it compiles its parser again, about
// 8 s with GCC -O2 and 25–50 s under the sanitizers (docs/performance.md,
// "Build time"). The commands' run() and the flag helpers ask which flags were
// given through flagGiven.

#include "commands.h"

#include "rb/core/error.h"
#include "rb/core/text.h"
#include "rb/scene/formats/scene_formats.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <map>
#include <new>
#include <set>
#include <string>
#include <vector>

namespace rb::cli {

namespace {
std::string builtinList() { return joined(builtinSceneNames()); }
}  // namespace

bool flagGiven(const CLI::App* app, const std::string& flag) { return app && app->count(flag) > 0; }

RenderCommand::RenderCommand(CLI::App& parent) {
    app = parent.add_subcommand("render", "Render a scene to EXR (and PNG)");
    sceneFlags.add(*app);
    parameterFlags.add(*app);
    app->add_option("--spp", spp, "Samples per pixel; the same as --iterations");
    app->add_option("--write-every", writeEveryIterations, "Also write the image every K iterations");
    app->add_option("--write-every-seconds", writeEverySeconds, "Also write the image every S seconds");
    app->add_option("-o,--output", output, "Output EXR (linear); default <scene>-<method>.exr");
    app->add_option("--png", png, "Also write an sRGB PNG");
    app->add_option("--exposure", exposure, "PNG exposure in stops");
    app->add_option("--display-server", displayServer,
                    "Show the image in the tev viewer at HOST:PORT as it renders (tev listens on 127.0.0.1:14158)");
    checkpointFlags.add(*app);
}

InfoCommand::InfoCommand(CLI::App& parent) {
    app = parent.add_subcommand("info", "Print patches, triangles, bounds, materials and emitted power; of an EXR "
                                        "image, its size and how raybundle made it");
    sceneFlags.add(*app);
}

CompareCommand::CompareCommand(CLI::App& parent) {
    app = parent.add_subcommand("compare", "Error of image A against reference B (EXR, PFM, PNG or Radiance HDR); "
                                           "see docs/compare.md");
    app->add_option("A", test, "Image to judge")->required();
    app->add_option("B", reference, "Reference image")->required();
    app->add_option("--blocks", blocks, "Also the signed relative error of every NxN-pixel block: the worst one, "
                                        "and how many are off by more than 1% and 2%");
    CLI::Option* image = app->add_option("--error-image", errorImage,
                                         "Write the per-pixel relative error (A-B)/max(|B|, eps) to this EXR, "
                                         "eps = 0.01 x the mean of |B|");
    app->add_option("--error", errorMode, "The error image's values: absolute (default) or signed")
        ->check(CLI::IsMember({"absolute", "signed"}))
        ->needs(image);
    app->add_flag("--json", json, "Print the results as one JSON object on stdout instead of text");
}

ConvergeCommand::ConvergeCommand(CLI::App& parent) {
    app = parent.add_subcommand("converge", "Relative L1 error against iterations for several sequences of "
                                            "randomization points (the paper's Figure 7) or iteration schemes, with "
                                            "--method bundle or light: writes PREFIX.csv and PREFIX.svg");
    sceneFlags.add(*app);
    parameterFlags.add(*app);
    app->add_option("--sequences", sequences, "Comma-separated: pcg, rand, drand48, halton, hammersley, pin, "
                                              "sobol-owen, halton-cp");
    app->add_option("--schemes", schemes, "Comma-separated iteration schemes to compare (normal, semi, dstep): "
                                          "one curve per sequence and scheme, labelled SEQUENCE/SCHEME (dstep: SEQUENCE/dstep:D)");
    app->add_option("--reference", reference, "Reference EXR; default: a long pcg run (see --reference-iterations)");
    app->add_option("--reference-iterations", referenceIterations,
                    "Iterations of the reference run made without --reference (default 16 x --iterations)");
    app->add_option("-o,--output", prefix, "Output prefix: writes PREFIX.csv and PREFIX.svg");
}

PlotCommand::PlotCommand(CLI::App& parent) {
    app = parent.add_subcommand("plot", "Log-log SVG plot of a CSV (one line per value of the group column)");
    app->add_option("csv", csv, "CSV file with a header row")->required();
    app->add_option("--x", xColumn, "Column for the x axis");
    app->add_option("--y", yColumn, "Column for the y axis");
    app->add_option("--group", groupColumn, "Column whose values name the lines");
    app->add_option("--title", title, "Plot title");
    app->add_option("-o,--output", output, "Output SVG")->required();
}

ConvertCommand::ConvertCommand(CLI::App& parent) {
    app = parent.add_subcommand("convert", "Write any scene raybundle reads as a JSON scene (docs/scene-format.md)");
    app->add_option("scene", scene, "built-in scene name or scene file (any format)")->required();
    app->add_option("output", output, "the JSON scene to write")->required();
}

MergeCommand::MergeCommand(CLI::App& parent) {
    app = parent.add_subcommand("merge", "Combine independent runs of one render (MPI ranks, --rank pieces, other "
                                         "seeds) into one EXR, weighted by their estimate counts; docs/cluster.md");
    app->add_option("images", inputs, "EXR images raybundle render wrote, of the same scene, method and parameters")
        ->required();
    app->add_option("-o,--output", output, "The merged EXR")->required();
    app->add_flag("-q,--quiet", quiet, "No summary line on stderr");
}

void SceneFlags::add(CLI::App& app) {
    m_app = &app;
    app.add_option("scene", scene, "A built-in scene (" + builtinList() + "; parameters as "
                                   "furnace:albedo=0.5,emission=0.5), or a " + sceneFormatList() + " file")
        ->required();
    app.add_option("--resolution", resolution, "Image size WxH, overriding the camera's");
    app.add_option("--patches", patches, "Subdivide uniformly to about N patches");
    app.add_option("--max-edge", maxEdge, "Subdivide until no patch edge is longer than this (scene units)");
    app.add_option("--max-edge-fraction", maxEdgeFraction,
                   "Cap patch edges at this fraction of the scene's bounding diameter unless --max-edge is given "
                   "(bundle default 1/16; 0 = off)");
    app.add_option("--split-contacts", splitContacts,
                   "bundle: cut patches where they run under another object (on, default) or keep them whole (off)");
}

void ParameterFlags::add(CLI::App& app) {
    m_app = &app;
    // One flag per name: the run's, then each method's, in table order; a
    // parameter several methods share (scheme, sequence) says so in its help.
    std::vector<std::string> order;
    struct Flag {
        ParameterSpec spec;
        std::vector<std::string> owners;
        std::set<std::string> defaults;
    };
    std::map<std::string, Flag> flags;
    for (const auto& row : runParameters()) {
        order.push_back(row.spec.name);
        flags[row.spec.name] = {row.spec, {}, {row.spec.defaultText}};
    }
    for (const Method& m : methods())
        for (const ParameterSpec& spec : m.parameters) {
            auto [it, fresh] = flags.try_emplace(spec.name, Flag{spec, {}, {}});
            if (fresh) order.push_back(spec.name);
            it->second.owners.push_back(m.name);
            it->second.defaults.insert(spec.defaultText);
        }
    for (const std::string& name : order) {
        const Flag& f = flags.at(name);
        std::string help = joined(f.owners);
        help += (help.empty() ? "" : ": ") + f.spec.doc;
        // One default where the methods agree (--sequence's differ: see --help-method).
        if (f.defaults.size() == 1) help += " [default " + *f.defaults.begin() + "]";
        app.add_option("--" + name, m_text[name], help)->type_name(f.spec.valueName());
    }
    app.add_flag("-q,--quiet", quiet, "No progress or log lines on stderr");
    app.add_option_function<std::string>(
        "--help-method",
        [](const std::string& name) {
            try {
                std::fputs(describeParameters(findMethod(name)).c_str(), stdout);
            } catch (const ParameterError& e) {
                throw InputError("--help-method: " + e.problem());
            }
            throw CLI::Success();
        },
        "List a method's parameters and their defaults, and exit");
}

void CheckpointFlags::add(CLI::App& app) {
    m_app = &app;
    app.add_option("--checkpoint", m_file,
                   "Save the render's state to FILE.rbck every --checkpoint-every-seconds, on SIGINT/SIGTERM and at "
                   "the end, for --resume");
    app.add_option("--checkpoint-every-seconds", m_everySeconds,
                   "Seconds between checkpoints (0: only on a signal and at the end) [default 300]");
    app.add_option("--resume", m_resume,
                   "Continue the render saved in a checkpoint FILE with its settings; give the scene and its flags "
                   "again; --iterations and --time may grow (the time counts every run)");
}

int runCommandLine(int argc, char** argv) {
    CLI::App app{"raybundle: physically based global illumination by stochastic iteration"};
    app.require_subcommand(1);
    // CLI11's own errors in the one-line form of every other error (before the
    // subcommands, which inherit it).
    app.failure_message([](const CLI::App*, const CLI::Error& e) {
        return std::string("raybundle: error: ") + e.what() + "\n";
    });
    RenderCommand render(app);
    InfoCommand info(app);
    CompareCommand compare(app);
    ConvergeCommand converge(app);
    PlotCommand plot(app);
    ConvertCommand convert(app);
    MergeCommand merge(app);
    render.invocation = merge.invocation = commandLineText(argc, argv);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::Success& e) {  // --help-method
        return app.exit(e);
    } catch (const InputError& e) {  // a flag's callback, e.g. --help-method with an unknown method
        std::fprintf(stderr, "raybundle: %s\n", e.what());
        return kInputErrorExitCode;
    } catch (const CLI::ParseError& e) {
        // Every user mistake exits with 2, CLI11's own codes included.
        app.exit(e);
        return kInputErrorExitCode;
    }
    try {
        if (app.got_subcommand(render.app)) return render.run();
        if (app.got_subcommand(info.app)) return info.run();
        if (app.got_subcommand(compare.app)) return compare.run();
        if (app.got_subcommand(converge.app)) return converge.run();
        if (app.got_subcommand(plot.app)) return plot.run();
        if (app.got_subcommand(convert.app)) return convert.run();
        if (app.got_subcommand(merge.app)) return merge.run();
    } catch (const InputError& e) {
        std::fprintf(stderr, "raybundle: %s\n", e.what());
        return kInputErrorExitCode;
    } catch (const std::bad_alloc&) {
        // What the estimates before allocation (core/memory.h) did not foresee,
        // such as a scene file too large to read: a resource limit, not a bug.
        std::fprintf(stderr, "raybundle: error: out of memory; lower the resolution, --eye-samples, "
                             "--map-resolution or --patches, or read a smaller scene\n");
        return kInputErrorExitCode;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "raybundle: internal error: %s\n", e.what());
        return 1;
    }
    return 1;
}

}  // namespace rb::cli
