# loom serve: the cloth of a draft and two threads, rendered progressively for a page in
# the browser (docs/serve.md). The page's files are built into the library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

set(page_dir ${CMAKE_CURRENT_SOURCE_DIR}/page)
set(page_cpp ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp)
add_custom_command(OUTPUT ${page_cpp}
    COMMAND ${CMAKE_COMMAND} -DDIR=${page_dir} -DOUT=${page_cpp}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
    DEPENDS ${page_dir}/index.html ${page_dir}/page.js ${page_dir}/page.css
        ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake)

add_library(loom_serve STATIC
    cloth_job.cpp      cloth_job.h
    cloth_settings.cpp cloth_settings.h
    page_assets.h      ${page_cpp}
    server.cpp         server.h
    top_view.cpp       top_view.h
)
target_link_libraries(loom_serve
    PUBLIC loom_inverse loom_yarn loom_render nlohmann_json::nlohmann_json
    PRIVATE loom_io loom_predict loom_core PkgConfig::HTTPLIB loom_warnings)
