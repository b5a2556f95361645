add_library(loom_render STATIC
    accel.cpp         accel.h
    bitmap_text.cpp   bitmap_text.h
    camera.cpp        camera.h
    curve_split.cpp   curve_split.h
    direct_lighting.cpp direct_lighting.h
    embree_geometry.cpp embree_geometry.h
    fabric_desc.cpp   fabric_desc.h
    emitters.cpp      emitters.h
    highlight_band.cpp highlight_band.h
    hit_point.cpp     hit_point.h
                      image.h
    image_compare.cpp image_compare.h
    light.cpp         light.h
    material.cpp      material.h
    mesh_primitives.cpp mesh_primitives.h
    micro_patch.cpp   micro_patch.h
    path_tracer.cpp   path_tracer.h
    pixel_loop.cpp    pixel_loop.h
                      scene.h
                      shape_data.h
    surface_bsdf.cpp  surface_bsdf.h
    two_scale_walk.cpp two_scale_walk.h
)
target_link_libraries(loom_render PUBLIC loom_fiber loom_yarn loom_math loom_core
    PRIVATE embree loom_warnings)
