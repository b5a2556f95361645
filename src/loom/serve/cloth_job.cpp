#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <variant>

#include <loom/core/error_line.h>
#include <loom/predict/cloth_cylinder.h>
#include <loom/render/path_tracer.h>
#include <loom/serve/cloth_job.h>
#include <loom/serve/top_view.h>
#include <loom/yarn/weave.h>

namespace loom::serve {

namespace {

constexpr int k_max_samples = 1024;

/// \p params with the light it lets through tinted: -ln(tint) / (pi / 2) more absorption
/// per channel (pi / 2: the mean chord of a unit circle crossed by parallel rays).
inverse::FiberParams tinted(inverse::FiberParams params, const std::array<double, 3>& t) {
    std::visit(
        [&](auto& p) {
            for (int c = 0; c < 3; ++c)
                p.sigma_a[c] += -std::log(t[std::size_t(c)]) / (std::numbers::pi / 2);
        },
        params);
    return params;
}

}  // namespace

ClothJob::ClothJob(const ClothSettings& settings, ClothInputs inputs)
    : m_thread([this, settings, inputs = std::move(inputs)]() mutable {
          run(settings, std::move(inputs));
      }) {}

ClothJob::~ClothJob() {
    m_stop = true;
    m_thread.join();
}

ClothJob::Status ClothJob::status() const {
    std::lock_guard lock(m_mutex);
    Status s = m_status;
    s.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    return s;
}

ClothJob::Status ClothJob::wait_for(int samples,
                                    std::chrono::milliseconds timeout) const {
    std::unique_lock lock(m_mutex);
    m_changed.wait_for(lock, timeout, [&] {
        return m_status.samples > samples || m_status.stage == "done"
               || m_status.stage == "failed";
    });
    lock.unlock();
    return status();
}

std::optional<render::Image> ClothJob::image() const {
    std::lock_guard lock(m_mutex);
    return m_image;
}

std::optional<render::Image> ClothJob::top() const {
    std::lock_guard lock(m_mutex);
    return m_top;
}

void ClothJob::set_stage(const std::string& stage) {
    {
        std::lock_guard lock(m_mutex);
        m_status.stage = stage;
    }
    m_changed.notify_all();
}

void ClothJob::run(ClothSettings settings, ClothInputs inputs) {
    try {
        yarn::WeaveOptions options;
        options.density = {settings.ends_per_cm, settings.picks_per_cm};
        options.thickness = settings.thickness;
        options.stop = &m_stop;
        const yarn::Weave weave = yarn::weave(inputs.draft, options);
        if (m_stop) return;
        {
            std::lock_guard lock(m_mutex);
            m_top = top_view(weave.patch, 512);
        }
        set_stage("rendering");

        predict::ClothCylinder c;
        c.res = settings.res;
        c.flat = settings.flat;
        const Eigen::AngleAxisd turn(settings.light_turn_deg * std::numbers::pi / 180,
                                     Eigen::Vector3d::UnitZ());
        c.light_position = turn * c.light_position;
        c.light_turn_deg += settings.light_turn_deg;
        const render::Scene scene = predict::cloth_scene(
            c, predict::cylinder_fabric(c, weave.patch, weave.plies),
            inverse::fiber_material(tinted(inputs.warp, settings.warp_tint)),
            inverse::fiber_material(tinted(inputs.weft, settings.weft_tint)));

        render::Image sum(c.res, c.res);
        int samples = 0;
        for (std::uint64_t pass = 1; samples < k_max_samples && !m_stop; ++pass) {
            const int spp = std::min(8, 1 << std::min<std::uint64_t>(pass - 1, 3));
            const render::RenderResult r = render::render(
                scene, {.seed = pass, .spp = spp, .stop = &m_stop, .progress = false});
            if (r.tiles_done < r.tiles) return;  // stopped
            for (std::size_t i = 0; i < sum.pixels.size(); ++i)
                sum.pixels[i] += r.image.pixels[i] * float(spp);
            samples += spp;
            render::Image mean = sum;
            for (auto& p : mean.pixels) p = p / float(samples);
            {
                std::lock_guard lock(m_mutex);
                m_image = std::move(mean);
                m_status.samples = samples;
            }
            m_changed.notify_all();
        }
        set_stage("done");
    } catch (...) {
        {
            std::lock_guard lock(m_mutex);
            m_status.stage = "failed";
            m_status.error = describe(std::current_exception());
        }
        m_changed.notify_all();
    }
}

}  // namespace loom::serve
