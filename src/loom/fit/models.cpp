#include <algorithm>
#include <numeric>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/fit/models.h>

namespace loom::fit {

std::string model_name(ModelKind kind) {
    switch (kind) {
        case ModelKind::Thread:
            return "thread";
        case ModelKind::ZhuLike:
            return "zhu";
        case ModelKind::ZhuImproved:
            return "zhu-improved";
    }
    return "?";
}

ModelKind parse_model(const std::string& name) {
    for (ModelKind k : {ModelKind::Thread, ModelKind::ZhuLike, ModelKind::ZhuImproved})
        if (model_name(k) == name) return k;
    throw Error(fmt::format("unknown model '{}' (thread, zhu or zhu-improved)", name),
                "fit");
}

namespace {

/// The mean single-chord transmittance over the offsets at sigma_a.
double mean_transmittance(const AzimuthalGeometry& g, double sigma_a) {
    double sum = 0;
    for (double l : g.chord) sum += std::exp(-sigma_a * l);
    return sum / double(g.chord.size());
}

double at_least(double x, double floor) {
    return std::max(x, floor);
}

}  // namespace

AzimuthalModel::AzimuthalModel(ModelKind kind, bool joint,
                               std::vector<AzimuthalGeometry> geometries,
                               std::span<const TargetSummary> summaries, int theta_bins)
    : m_kind(kind),
      m_joint(joint),
      m_theta_bins(theta_bins),
      m_geometries(std::move(geometries)) {
    require(!m_geometries.empty() && summaries.size() == m_geometries.size(),
            "a model needs one target summary per incidence angle", "fit");
    require(joint || m_geometries.size() == 1,
            "a per-angle fit takes exactly one incidence angle", "fit");
    require(theta_bins >= 0 && theta_bins <= 100000,
            fmt::format("theta bins {} is outside [0, 100000]", theta_bins), "fit");
    require(
        theta_bins == 0 || kind == ModelKind::Thread,
        "the zhu models fit azimuthal (sim2d) targets only; sim3d targets need --model "
        "thread",
        "fit");
    // Initial guesses: lobe energies split the targets' forward and back energy.
    double forward = 0, back = 0, sigma = 0, transmittance = 0;
    for (size_t i = 0; i < summaries.size(); ++i) {
        forward += summaries[i].forward / double(summaries.size());
        back += summaries[i].back / double(summaries.size());
        sigma += at_least(summaries[i].sigma_a_guess, 1e-3) / double(summaries.size());
    }
    for (const AzimuthalGeometry& g : m_geometries)
        transmittance += mean_transmittance(g, sigma) / double(m_geometries.size());
    transmittance = at_least(transmittance, 1e-3);
    const ParameterSpec sigma_spec{"sigma_a", sigma, 0, Infinity, 0.05};
    auto beta = [](const char* name, double x) {
        return ParameterSpec{name, x, 0.01, 1, 0.05};
    };

    switch (kind) {
        case ModelKind::Thread: {
            // Each lobe in its single-fiber role: a narrow R and TRT (whose h average
            // still spreads over the back half-plane, TRT with its caustic), a wide TT
            // for the forward peak.
            double l0 = at_least(0.8 * back, 1e-3);
            double l1 = at_least(forward / transmittance, 1e-3);
            double l2 = at_least(0.2 * back / transmittance, 1e-3);
            if (joint) {
                m_parameters = {{"r0a", 0, -Infinity, Infinity, 0.02},
                                {"r0b", 0, -Infinity, Infinity, 0.02},
                                {"r0c", l0, -Infinity, Infinity, 0.02},
                                {"r1a", l1, 0, Infinity, 0.05},
                                {"r2a", 0.5 / l2, 0, Infinity, 0.05},
                                {"r2b", 0.5 / l2, 1e-3, Infinity, 0.05},
                                {"r2c", 0, -Infinity, Infinity, 0.02}};
            } else {
                m_parameters = {{"lambda_0", l0, 0, Infinity, 0.05},
                                {"lambda_1", l1, 0, Infinity, 0.05},
                                {"lambda_2", l2, 0, Infinity, 0.05}};
            }
            m_parameters.push_back(beta("beta_0", 0.2));
            m_parameters.push_back(beta("beta_1", 0.6));
            m_parameters.push_back(beta("beta_2", 0.1));
            m_parameters.push_back(sigma_spec);
            if (theta_bins > 0) {
                for (const char* name : {"alpha_0", "alpha_1", "alpha_2"})
                    m_parameters.push_back(beta(name, 0.3));
                m_parameters.push_back({"tilt", 0, -10, 10, 0.05});
            }
            break;
        }
        case ModelKind::ZhuLike:
            m_parameters = {sigma_spec, beta("beta", 0.5), {"d_b", 0.5, 0, 1, 0.05}};
            break;
        case ModelKind::ZhuImproved:
            m_parameters = {
                sigma_spec,
                beta("beta", 0.5),
                {"back_energy", at_least(0.5 * back, 1e-3), 0, Infinity, 0.05},
                {"back_width", 1.0, 0.02, Pi, 0.05}};
            break;
    }
}

fiber::ThreadParams<double, 3> AzimuthalModel::thread_params(std::span<const double> x,
                                                             double beta_m) const {
    require(m_kind == ModelKind::Thread, "only the thread model is a thread BCSDF",
            "fit");
    const fiber::ThreadParams<double, 1> fitted = thread_at(x);
    fiber::ThreadParams<double, 3> t;
    t.eta = fitted.eta;
    t.sigma_a = Spectrum<double, 3>(fitted.sigma_a[0]);
    t.beta_m = m_theta_bins > 0 ? fitted.beta_m : std::array{beta_m, beta_m, beta_m};
    t.beta_n = fitted.beta_n;
    t.tilt = fitted.tilt;
    t.scale = fitted.scale;
    return t;
}

}  // namespace loom::fit
