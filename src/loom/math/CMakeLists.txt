# Header-only: templated on the scalar type so float, double and Dual<N> share one source.
add_library(loom_math INTERFACE)
target_sources(loom_math INTERFACE FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/src FILES
    autodiff.h  bspline.h  frame.h  fresnel.h  microfacet.h  sampling.h  scalar.h  special.h
    spectrum.h
    vec.h)
target_link_libraries(loom_math INTERFACE loom_core Eigen3::Eigen)
