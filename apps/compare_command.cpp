#include "commands.h"

#include "rb/image/image_io.h"

#include <cstdio>

namespace rb::cli {

CompareCommand::CompareCommand(CLI::App& parent) {
    app = parent.add_subcommand("compare", "Error of image A against reference B (EXR or PFM)");
    app->add_option("A", test, "Image to judge")->required();
    app->add_option("B", reference, "Reference image")->required();
}

int CompareCommand::run() {
    Film a = readImage(test), b = readImage(reference);
    ImageErrors e = compareImages(a, b);
    std::printf("relative L1  %.6g\nRMSE         %.6g\nrelMSE       %.6g\n", e.relativeL1, e.rmse, e.relMse);
    return 0;
}

}  // namespace rb::cli
