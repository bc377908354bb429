#pragma once
// Helpers shared by the bundle module's statistical tests.

#include "rb/transport/bundle/bundle_iteration.h"

#include <cmath>
#include <vector>

namespace rb::test {

/// Batch means of the image estimate over iterations. Iterations of one chain
/// are correlated (L_n depends on L_{n-1}, with lag-k correlation ≈ ρ^k), so the
/// per-iteration spread would underestimate the error of the mean. Batches of
/// length ≫ 1/(1-ρ) are nearly independent, and the spread of their means gives
/// an honest standard error [standard MCMC batch means].
struct BatchMeans {
    std::vector<Film> batches;   ///< the mean image of each batch
    double mean(size_t pixel, int channel) const {
        double s = 0;
        for (const Film& f : batches) s += double(f[pixel][channel]);
        return s / double(batches.size());
    }
    double standardError(size_t pixel, int channel) const {
        double m = mean(pixel, channel), s2 = 0;
        for (const Film& f : batches) s2 += (double(f[pixel][channel]) - m) * (double(f[pixel][channel]) - m);
        double b = double(batches.size());
        return std::sqrt(s2 / (b - 1) / b);
    }
    /// The same for the mean over all pixels of channel c.
    void imageMean(int channel, double& mean, double& standardError) const {
        std::vector<double> m;
        for (const Film& f : batches) {
            double s = 0;
            for (size_t p = 0; p < f.size(); ++p) s += double(f[p][channel]);
            m.push_back(s / double(f.size()));
        }
        mean = 0;
        for (double x : m) mean += x;
        mean /= double(m.size());
        double s2 = 0;
        for (double x : m) s2 += (x - mean) * (x - mean);
        standardError = std::sqrt(s2 / double(m.size() - 1) / double(m.size()));
    }
};

/// Runs `burnIn` iterations unaveraged, then `batches` batches of `length`.
inline BatchMeans runBatches(BundleIteration& it, int burnIn, int batches, int length) {
    for (int i = 0; i < burnIn; ++i) it.step(false);
    BatchMeans out;
    std::vector<double> previous(it.imageSums().size(), 0.0);
    for (int b = 0; b < batches; ++b) {
        for (int i = 0; i < length; ++i) it.step(true);
        const std::vector<double>& now = it.imageSums();
        Film batch(it.imageWidth(), it.imageHeight());
        for (size_t p = 0; p < batch.size(); ++p)
            for (int c = 0; c < 3; ++c) batch[p][c] = float((now[3 * p + c] - previous[3 * p + c]) / length);
        previous = now;
        out.batches.push_back(batch);
    }
    return out;
}

}  // namespace rb::test
