#include "commands.h"

#include "rb/image/image_compare.h"
#include "rb/image/image_io.h"

#include "rb/core/error.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>

namespace rb::cli {

int CompareCommand::run() {
    if (blocks < 0) throw InputError("--blocks: must be >= 1, got " + std::to_string(blocks));
    if (!errorImage.empty() && (errorImage.size() < 4 || errorImage.compare(errorImage.size() - 4, 4, ".exr") != 0))
        throw InputError(FileLoc{errorImage}, "--error-image: the error image is an OpenEXR, give it a .exr name");
    const Film a = readImage(test), b = readImage(reference);
    if (a.width() != b.width() || a.height() != b.height())
        throw InputError(FileLoc{test}, "image is " + std::to_string(a.width()) + "x" + std::to_string(a.height()) +
                                            " but reference " + reference + " is " + std::to_string(b.width()) + "x" +
                                            std::to_string(b.height()));
    const ImageErrors e = compareImages(a, b);
    BlockSummary summary;
    if (blocks > 0) summary = summarizeBlocks(a, b, blocks);
    const ErrorSign sign = errorMode == "signed" ? ErrorSign::Signed : ErrorSign::Absolute;
    const double epsilon = relativeErrorEpsilon(b);
    // The image first: a failed write leaves neither it nor a report.
    if (!errorImage.empty()) writeExr(errorImage, relativeErrorImage(a, b, sign));

    if (json) {
        // Infinite or NaN numbers (a black reference, NaN pixels) print as null.
        nlohmann::ordered_json out{{"test", test},
                                   {"reference", reference},
                                   {"width", a.width()},
                                   {"height", a.height()},
                                   {"relative_l1", e.relativeL1},
                                   {"rmse", e.rmse},
                                   {"rel_mse", e.relMse},
                                   {"mean_abs_error", e.meanAbsError},
                                   {"max_abs_error", e.maxAbsError}};
        out["blocks"] = nullptr;
        if (blocks > 0)
            out["blocks"] = {{"size", summary.size},
                             {"count", summary.count},
                             {"worst", {{"x", summary.worst.x}, {"y", summary.worst.y},
                                        {"relative", summary.worst.relative}}},
                             {"over_1_percent", summary.over1Percent},
                             {"over_2_percent", summary.over2Percent}};
        out["error_image"] = nullptr;
        if (!errorImage.empty())
            out["error_image"] = {{"path", errorImage}, {"mode", errorMode}, {"epsilon", epsilon}};
        std::printf("%s\n", out.dump(2).c_str());
        return 0;
    }
    std::printf("relative L1  %.6g\nRMSE         %.6g\nrelMSE       %.6g\n", e.relativeL1, e.rmse, e.relMse);
    if (blocks > 0)
        std::printf("blocks       %zu of %dx%d\nworst block  %+.4f at (%d, %d)\nover 1%%      %d\nover 2%%      %d\n",
                    summary.count, blocks, blocks, summary.worst.relative, summary.worst.x, summary.worst.y,
                    summary.over1Percent, summary.over2Percent);
    if (!errorImage.empty())
        std::printf("error image  %s (%s, epsilon %.6g)\n", errorImage.c_str(), errorMode.c_str(), epsilon);
    return 0;
}

}  // namespace rb::cli
