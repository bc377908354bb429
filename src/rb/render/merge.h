#pragma once
// `raybundle merge`: independent runs of one render, each an EXR with its
// provenance (image/provenance.h), combined into one image weighted by their
// estimate counts, the arithmetic MPI ranks use (ImageMerge). Runs may differ
// in seed, rank, iterations, time and threads (none changes what a chain
// converges to); anything else is another render and is refused, and so is
// the same chain twice, which is not an independent run (docs/cluster.md).

#include "rb/image/film.h"
#include "rb/image/image_sum.h"
#include "rb/image/provenance.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rb {

/// One image to merge, as read from its file.
struct MergePart {
    std::string path;
    Film image;
    Provenance provenance;
};

/// Reads an image and its provenance; InputError naming `path` when it has none.
MergePart readMergePart(const std::string& path);

struct Merged {
    Film image;
    Provenance provenance;  ///< the parts' chains in order, their seconds summed, `parts` their paths
};

/// The parts, added one at a time so that only their sum is held.
class RunMerge {
public:
    /// `commandLine`: the merge's, for the result's provenance.
    explicit RunMerge(std::string commandLine) : m_commandLine(std::move(commandLine)) {}
    /// InputError naming `part` when another method, image size, scene
    /// (hash) or parameter sets it apart from the first part, or when it holds
    /// a chain an earlier part holds (the same streams::rankSeed(seed, rank)).
    void add(const MergePart& part);
    Merged result() const;

private:
    std::string m_commandLine;
    std::string m_firstPath;
    Provenance m_first;  ///< the first part's
    int m_width = 0, m_height = 0;
    std::map<uint64_t, std::string> m_chains;  ///< each chain's generator seed, and the part that brought it
    std::vector<ChainRecord> m_records;
    std::vector<std::string> m_parts;
    double m_seconds = 0;
    ImageMerge m_merge;
};

}  // namespace rb
