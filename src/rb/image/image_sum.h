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

/// The images of independent runs of one render (MPI ranks, the files of
/// `raybundle merge`) as one: Σ n_r·image_r / Σ n_r, n_r each run's estimate
/// count (Integrator::estimateCount), summed in double from the float images
/// in the order added, divided in double and rounded to float once. MPI ranks
/// (render/ranks.h) combine in rank order and merge in file order through
/// this one class, so a run of N ranks and the merge of its ranks run one by
/// one agree bit for bit. With no estimate in any run (all ended in burn-in)
/// the first image stands.
class ImageMerge {
public:
    /// An image of the first's size, with its estimate count (>= 0).
    void add(const Film& image, int64_t estimates);
    bool empty() const { return m_parts == 0; }
    int64_t estimates() const { return m_sum.count; }
    Film result() const;

private:
    ImageSum m_sum;
    Film m_first;
    size_t m_parts = 0;
};

}  // namespace rb
