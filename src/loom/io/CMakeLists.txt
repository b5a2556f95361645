# The only module (with apps) that reads and writes files and text.
add_library(loom_io STATIC
    capture_file.cpp  capture_file.h
    circles_file.cpp  circles_file.h
    curve_file.cpp    curve_file.h
    exr_input.cpp     exr_input.h
    fiber_models.cpp  fiber_models.h
    fit_json.cpp      fit_json.h
    image_file.cpp    image_file.h
    json_read.cpp     json_read.h
    mesh_file.cpp     mesh_file.h
    patch_files.cpp   patch_files.h
    scene_bsdfs.cpp   scene_bsdfs.h
    scene_build.cpp   scene_build.h
    scene_fabric.cpp  scene_fabric.h
    scene_lights.cpp  scene_lights.h
    scene_properties.cpp scene_properties.h
    scene_sensor.cpp  scene_sensor.h
    scene_shapes.cpp  scene_shapes.h
    scene_xml.cpp     scene_xml.h
    sim2d_json.cpp    sim2d_json.h
    stb_input.cpp     stb_input.h
    text_scan.cpp     text_scan.h
    wif_file.cpp      wif_file.h
)
target_link_libraries(loom_io PUBLIC loom_inverse loom_sim2d loom_fit loom_yarn loom_render
    loom_core nlohmann_json::nlohmann_json PRIVATE pugixml::pugixml loom_warnings)
target_link_libraries(loom_io PRIVATE OpenEXR::OpenEXR)
target_include_directories(loom_io SYSTEM PRIVATE ${STB_INCLUDE_DIR})
