# The only module (with apps) that reads and writes files and text.
add_library(loom_io STATIC
    circles_file.cpp  circles_file.h
    fit_json.cpp      fit_json.h
    json_read.cpp     json_read.h
    patch_files.cpp   patch_files.h
    sim2d_json.cpp    sim2d_json.h
    wif_file.cpp      wif_file.h
)
target_link_libraries(loom_io PUBLIC loom_sim2d loom_fit loom_yarn loom_core
    nlohmann_json::nlohmann_json PRIVATE loom_warnings)
