#include "commands.h"

#include "rb/image/image_io.h"

#include "rb/core/error.h"

#include <cmath>
#include <cstdio>

namespace rb::cli {

CompareCommand::CompareCommand(CLI::App& parent) {
    app = parent.add_subcommand("compare", "Error of image A against reference B (EXR or PFM)");
    app->add_option("A", test, "Image to judge")->required();
    app->add_option("B", reference, "Reference image")->required();
    app->add_option("--blocks", blocks, "Also the signed relative error of every NxN-pixel block: the worst one, "
                                        "and how many are off by more than 1% and 2%");
}

int CompareCommand::run() {
    Film a = readImage(test), b = readImage(reference);
    ImageErrors e = compareImages(a, b);
    std::printf("relative L1  %.6g\nRMSE         %.6g\nrelMSE       %.6g\n", e.relativeL1, e.rmse, e.relMse);
    if (blocks == 0) return 0;
    if (blocks < 0) throw InputError("--blocks: must be >= 1, got " + std::to_string(blocks));
    std::vector<BlockError> errors = blockErrors(a, b, blocks);
    if (errors.empty()) throw InputError("--blocks: no " + std::to_string(blocks) + "x" + std::to_string(blocks) +
                                         " block fits the image with a non-black reference");
    const BlockError* worst = &errors.front();
    int over1 = 0, over2 = 0;
    for (const BlockError& be : errors) {
        if (std::fabs(be.relative) > std::fabs(worst->relative)) worst = &be;
        over1 += std::fabs(be.relative) > 0.01;
        over2 += std::fabs(be.relative) > 0.02;
    }
    std::printf("blocks       %zu of %dx%d\nworst block  %+.4f at (%d, %d)\nover 1%%      %d\nover 2%%      %d\n",
                errors.size(), blocks, blocks, worst->relative, worst->x, worst->y, over1, over2);
    return 0;
}

}  // namespace rb::cli
