// The Integrator face of the ray-bundle method, in any of its iteration schemes
// with burn-in (SK98 §2): the first settings.burnIn iterations are run but not
// averaged (D-step rounds that up to a walk start, bundle_iteration.h).

#include "rb/core/check.h"
#include "rb/transport/bundle/bundle.h"
#include "rb/transport/bundle/bundle_iteration.h"

#include <sstream>

namespace rb {

namespace {

class BundleIntegrator final : public Integrator {
public:
    BundleIntegrator(const Scene& scene, const RenderSettings& settings, const BundleOptions& options,
                     std::unique_ptr<PointSequence> directions)
        : m_burnIn(settings.burnIn),
          m_sequenceName(directions ? directions->name() : std::string("strata")),
          m_iteration(scene, settings, options, std::move(directions)) {}

    void iterate(int64_t index) override {
        RB_CHECK(index == m_next);  // the chain is sequential: L_n needs L_{n-1}
        m_iteration.step(index >= m_burnIn);
        ++m_next;
    }
    Film image() const override { return m_iteration.image(); }
    std::vector<const ImageSum*> imageSums() const override { return m_iteration.imageSums(); }
    void saveState(StateWriter& out) const override { out.state("iteration", m_iteration); }
    void loadState(StateReader& in) override {
        in.state("iteration", m_iteration);
        m_next = m_iteration.iterations();
    }
    /// The iterations estimated: after burn-in, and under D-step from the
    /// first walk start on; the eye's direct light and the gather, estimated
    /// in some of them, are averages of their own inside each image.
    int64_t estimateCount() const override { return m_iteration.estimates(); }
    std::string describe() const override {
        std::ostringstream os;
        os << m_iteration.options().describe() << " map=" << m_iteration.mapResolution()
           << " transfer-map=" << m_iteration.transferMapResolution()
           << " sequence=" << m_sequenceName << " patches=" << m_iteration.geometry().size()
           << " bytes/patch=" << m_iteration.bytesPerPatch();
        return os.str();
    }

private:
    int64_t m_burnIn;
    std::string m_sequenceName;
    BundleIteration m_iteration;
    int64_t m_next = 0;
};

}  // namespace

std::unique_ptr<Integrator> makeBundleIntegrator(const Scene& scene, const RenderSettings& settings,
                                                 const BundleOptions& options,
                                                 std::unique_ptr<PointSequence> directions) {
    return std::make_unique<BundleIntegrator>(scene, settings, options, std::move(directions));
}

}  // namespace rb
