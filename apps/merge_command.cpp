#include "commands.h"

#include "rb/core/error.h"
#include "rb/image/image_io.h"
#include "rb/render/merge.h"

#include <cstdio>

namespace rb::cli {

int MergeCommand::run() {
    if (output.empty()) throw InputError("--output: the file name is empty");
    checkOutputPath("--output", output, ".exr");
    RunMerge merge(invocation);
    for (const std::string& path : inputs) merge.add(readMergePart(path));
    const Merged merged = merge.result();
    writeExr(output, merged.image, nullptr, provenanceAttributes(merged.provenance));
    if (!quiet)
        std::fprintf(stderr, "raybundle: merged %zu images, %zu chains, %lld estimates; wrote %s\n", inputs.size(),
                     merged.provenance.chains.size(), (long long)merged.provenance.estimates(), output.c_str());
    return 0;
}

}  // namespace rb::cli
