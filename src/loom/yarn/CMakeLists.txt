add_library(loom_yarn STATIC
    contact_grid.cpp contact_grid.h
    cover.cpp        cover.h
    gauss_newton.cpp gauss_newton.h
    patch.cpp        patch.h
    patch_plies.cpp  patch_plies.h
    plies.cpp        plies.h
    relax.cpp        relax.h relax_terms.h
    weave.cpp        weave.h
    weave_draft.cpp  weave_draft.h
)
target_link_libraries(loom_yarn PUBLIC loom_math loom_core Eigen3::Eigen PRIVATE loom_warnings)
