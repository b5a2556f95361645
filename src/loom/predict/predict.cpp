#include <algorithm>
#include <cmath>
#include <utility>

#include <loom/core/timer.h>
#include <loom/predict/predict.h>

namespace loom::predict {

namespace {

/// The cloth of \p scene rendered with \p seed at \p spp (0: the scene's); nullopt if
/// \p stop ended it early.
std::optional<render::Image> render_cloth(const render::Scene& scene, std::uint64_t seed,
                                          int spp, const std::atomic<bool>* stop) {
    render::RenderResult r =
        render::render(scene, {.seed = seed, .spp = spp, .stop = stop});
    if (r.tiles_done < r.tiles) return std::nullopt;
    return std::move(r.image);
}

}  // namespace

render::Material thread_material(const fiber::ThreadParams<double, 3>& params) {
    return render::FiberMaterial{
        fiber::ThreadBcsdf<Float, 3>(fiber::cast_params<Float>(params))};
}

std::optional<ReferenceCloth> compare_reference(
    const render::Scene& scene, const render::Image& cloth,
    const std::array<render::Material, 2>& yarns, const std::atomic<bool>* stop) {
    const Timer timer;
    ReferenceCloth r;
    r.scene = scene;
    for (const render::FabricDesc& f : r.scene.fabrics) {
        r.scene.materials[std::size_t(f.warp_material)] = yarns[0];
        r.scene.materials[std::size_t(f.weft_material)] = yarns[1];
    }
    // Blocks of 1/32 of the image: 2.9 mm of cloth on the default cylinder, where a plain
    // weave's repeat is 2 mm.
    r.block = std::max(1, scene.camera.width / 32);
    const std::vector<bool> mask = render::fabric_pixels(scene);
    const int half = std::max(1, scene.spp / 2);
    std::optional<render::Image> a = render_cloth(r.scene, 2, half, stop);
    if (!a) return std::nullopt;
    const std::optional<render::Image> b = render_cloth(r.scene, 3, half, stop);
    if (!b) return std::nullopt;
    r.noise = render::compare_blocks(*a, *b, mask, r.block).relative_rms / std::sqrt(2.0);
    for (std::size_t i = 0; i < a->pixels.size(); ++i)
        a->pixels[i] = (a->pixels[i] + b->pixels[i]) * 0.5f;
    r.image = std::move(*a);
    r.difference = render::compare_blocks(cloth, r.image, mask, r.block);
    r.seconds = timer.seconds();
    return r;
}

Prediction predict(const inverse::Capture& capture, const PredictOptions& options,
                   const PredictHook& on_step) {
    const auto report = [&](PredictStep step, const Prediction& p) {
        if (on_step) on_step(step, p);
    };
    const std::atomic<bool>* stop = options.invert.stop;
    const yarn::WeaveDraft draft = yarn::builtin_draft(options.pattern);
    // The cloth's settings are checked before the minutes of the inversion (0: the
    // draft's own, as yarn::weave takes them).
    yarn::validate(yarn::resolved(options.density, draft));
    if (options.thickness != 0) yarn::with_thickness(draft, options.thickness);
    Prediction p;

    // 1. The thread from its photos.
    Timer timer;
    p.inversion = inverse::invert(capture, options.invert);
    p.invert_seconds = timer.seconds();
    if (!p.inversion.complete) return p;
    report(PredictStep::Inverted, p);

    // 2. The fabric.
    timer.restart();
    yarn::WeaveOptions weave;
    weave.density = options.density;
    weave.thickness = options.thickness;
    weave.stop = stop;
    p.weave = yarn::weave(draft, weave);
    p.weave_seconds = timer.seconds();
    if (!p.weave.complete) return p;
    report(PredictStep::Woven, p);

    // 3. The cloth on the cylinder, and the cloth of the reference yarns.
    const render::Material thread = inverse::fiber_material(p.inversion.best().params);
    p.scene = cloth_scene(options.cylinder,
                          cylinder_fabric(options.cylinder, p.weave.patch, p.weave.plies),
                          thread, thread);
    p.cloth = render::render(p.scene, {.seed = 1, .stop = stop});
    report(PredictStep::Rendered, p);
    if (p.cloth.tiles_done < p.cloth.tiles) return p;
    if (options.reference_yarns) {
        p.reference =
            compare_reference(p.scene, p.cloth.image, *options.reference_yarns, stop);
        if (!p.reference) return p;
        report(PredictStep::Compared, p);
    }
    p.complete = true;
    return p;
}

}  // namespace loom::predict
