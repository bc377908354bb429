#pragma once
// The one image accumulator: per-pixel RGB sums of estimates and how many
// estimates they hold. Every integrator keeps its image as one or more of
// these (Integrator::imageSums()) and weights them into a Film; runs of the
// same settings combine by summing them (merge), which is what MPI ranks,
// merged outputs and checkpoints need.

#include "rb/core/state_archive.h"
#include "rb/image/film.h"

#include <cstdint>
#include <vector>

namespace rb {

struct ImageSum {
    std::vector<double> sums;  ///< 3 per pixel, row-major, y down
    int64_t count = 0;         ///< estimates summed into `sums`

    ImageSum() = default;
    explicit ImageSum(size_t pixels) : sums(3 * pixels, 0.0) {}
    bool empty() const { return sums.empty(); }
    /// Adds another run's sums and count (the same image size).
    void merge(const ImageSum& other);
    /// The sums and the count, for a checkpoint; loading needs the same image size.
    void saveState(StateWriter& out) const;
    void loadState(StateReader& in);
};

struct WeightedSum {
    const ImageSum* sum;
    double scale;  ///< 0: left out
};

/// Σ scale · sums per pixel, in double, rounded to float once, added to
/// `base` when given (the light methods' deterministic emitter image).
Film weightedImage(int width, int height, const std::vector<WeightedSum>& parts, const Film* base = nullptr);

}  // namespace rb
