#pragma once

#include <loom/render/image.h>
#include <loom/yarn/patch.h>

namespace loom::serve {

/// \brief The patch seen from above, two by two repeats: each yarn its centerline
/// widened to its width (a capsule swept along it), the upper yarn where two cross (a
/// height buffer), brighter the higher; warp ends bluish, weft picks orange, tinted by
/// the draft's colours. \p size pixels on the longer side.
render::Image top_view(const yarn::Patch& patch, int size);

}  // namespace loom::serve
