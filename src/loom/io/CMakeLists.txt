# The only module (with apps) that reads and writes files and text.
add_library(loom_io STATIC
    # The fiber-model registry: each model's scene plugin, XML writer and JSON
    fiber_models.cpp             fiber_models.h
    # Mitsuba scene XML: its IR, the parser and writer, and the build of a render scene
    scene/scene_bsdfs.cpp        scene/scene_bsdfs.h
    scene/scene_build.cpp        scene/scene_build.h
    scene/scene_fabric.cpp       scene/scene_fabric.h
    scene/scene_lights.cpp       scene/scene_lights.h
    scene/scene_object.cpp       scene/scene_object.h
    scene/scene_properties.cpp   scene/scene_properties.h
    scene/scene_sensor.cpp       scene/scene_sensor.h
    scene/scene_shapes.cpp       scene/scene_shapes.h
    scene/scene_xml.h
    scene/scene_xml_parse.cpp
    scene/scene_xml_write.cpp
    scene/yarn_bsdfs.cpp         scene/yarn_bsdfs.h
    # Other programs' file formats: meshes, curves, images, WIF, circles
    formats/circles_file.cpp     formats/circles_file.h
    formats/curve_file.cpp       formats/curve_file.h
    formats/error_jump.h
    formats/exr_input.cpp        formats/exr_input.h
    formats/image_file.cpp       formats/image_file.h
    formats/mesh_file.cpp        formats/mesh_file.h
    formats/jpeg_input.cpp       formats/jpeg_input.h
    formats/patch_export.cpp     formats/patch_export.h
    formats/png_input.cpp        formats/png_input.h
    formats/text_scan.cpp        formats/text_scan.h
    formats/wif_file.cpp         formats/wif_file.h
    # Loom's own JSON documents, each schema's reader and writer in one file
    schemas/capture_json.cpp     schemas/capture_json.h
    schemas/fiber_json.cpp       schemas/fiber_json.h
    schemas/fit_json.cpp         schemas/fit_json.h
    schemas/json_read.cpp        schemas/json_read.h
    schemas/patch_json.cpp       schemas/patch_json.h
    schemas/sim2d_json.cpp       schemas/sim2d_json.h
)
target_link_libraries(loom_io PUBLIC loom_inverse loom_sim2d loom_fit loom_yarn loom_render
    loom_core nlohmann_json::nlohmann_json PRIVATE pugixml::pugixml loom_warnings)
target_link_libraries(loom_io PRIVATE OpenEXR::OpenEXR JPEG::JPEG PNG::PNG)
target_include_directories(loom_io SYSTEM PRIVATE ${STB_INCLUDE_DIR})
