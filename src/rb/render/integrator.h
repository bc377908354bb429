#pragma once
// What every rendering method looks like to the driver: a sequence of
// iterations (a pass of one sample per pixel for the path tracer, one global
// direction for the ray-bundle method, one batch of chain steps for the light
// tracers), each folded into a running image estimate.

#include "rb/core/error.h"
#include "rb/core/state_archive.h"
#include "rb/image/film.h"
#include "rb/image/image_sum.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rb {

class Integrator {
public:
    virtual ~Integrator() = default;
    /// Performs iteration `index` (0, 1, 2, ... in order) and folds it into the image.
    /// Must be deterministic given the settings' seed and thread count.
    virtual void iterate(int64_t index) = 0;
    /// The current estimate: the average of the iterations so far (after burn-in).
    virtual Film image() const = 0;
    /// The accumulators image() weights: summing them over runs of the same
    /// settings and seeds apart merges those runs (image/image_sum.h).
    virtual std::vector<const ImageSum*> imageSums() const = 0;
    /// How many estimates image() averages: its weight where independent
    /// runs combine (ImageMerge in image/image_sum.h: MPI ranks, `raybundle merge`).
    virtual int64_t estimateCount() const = 0;
    /// What one iteration is called in progress output, e.g. "spp" or "iterations".
    virtual std::string unitName() const { return "iterations"; }
    /// One line with the method and all of its settings, logged at startup.
    virtual std::string describe() const = 0;
    /// Everything the next iterations depend on (estimates, radiance, every
    /// generator's position), so that a fresh integrator of the same scene and
    /// settings that loads it continues bit for bit (render/checkpoint.h).
    /// Not pure, so that a test's stand-in need not say it has none.
    virtual void saveState(StateWriter&) const { throw InputError("this integrator cannot save its state"); }
    virtual void loadState(StateReader&) { throw InputError("this integrator cannot load a state"); }
};

}  // namespace rb
