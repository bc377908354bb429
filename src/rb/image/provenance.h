#pragma once
// How an image raybundle wrote was made, in its OpenEXR header as string
// attributes "raybundle:*": the method, the parameters, the scene's hash and
// the chains the image combines (docs/cluster.md). `raybundle merge` reads it
// to weight runs by their estimate counts and to refuse runs of another
// render; `raybundle info image.exr` prints it.

#include "rb/image/image_io.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rb {

/// One chain of stochastic iteration in an image: its run's seed, its rank
/// (the chain's generator is streams::rankSeed(seed, rank)), and its counts.
struct ChainRecord {
    uint64_t seed = 0;
    int64_t rank = 0;
    int64_t iterations = 0;
    int64_t estimates = 0;  ///< Integrator::estimateCount: the chain's weight
    bool operator==(const ChainRecord&) const = default;
};

struct Provenance {
    std::string version;      ///< raybundle's version, of the binary that wrote the file
    std::string method;
    std::string scene;        ///< as named on the command line
    std::string sceneHash;    ///< sceneHashHex of the scene as built for the method
    std::string commandLine;  ///< of the command that wrote the file
    std::string parameters;   ///< the run's parameters, ParameterSet::toJson() as JSON text
    double seconds = 0;       ///< wall-clock seconds of the render (a merge: its parts' sum)
    std::vector<ChainRecord> chains;  ///< in the order the image combines them
    std::vector<std::string> parts;   ///< a merge: the files it combined, in order

    int64_t estimates() const;   ///< Σ over the chains
    int64_t iterations() const;  ///< Σ over the chains
};

/// The header's attributes: raybundle:version, method, scene, sceneHash,
/// commandLine, parameters, seconds, chains (JSON [{seed, rank, iterations,
/// estimates}, ...]), parts (a merge's, JSON), and for people reading the
/// header the totals estimates, iterations and ranks (the chain count), with
/// seed and rank where the chains share one.
ImageAttributes provenanceAttributes(const Provenance& p);
/// The provenance in `attributes` of the image at `path`: nullopt when it has
/// none (no raybundle:version); InputError naming `path` when it is malformed.
std::optional<Provenance> readProvenance(const ImageAttributes& attributes, const std::string& path);

}  // namespace rb
