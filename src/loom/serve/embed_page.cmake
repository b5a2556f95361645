# Writes OUT, a C++ file that holds the page's files (DIR/index.html, page.js, page.css)
# as raw string literals: the server needs no files at run time. Run by CMake at build
# time (src/loom/serve/CMakeLists.txt).
set(files "index.html|/|text/html" "page.js|/page.js|text/javascript"
          "page.css|/page.css|text/css")
set(text "// Generated from src/loom/serve/page by embed_page.cmake: do not edit.\n")
string(APPEND text "#include <loom/serve/page_assets.h>\n\nnamespace loom::serve {\n\n")
string(APPEND text "namespace {\nconstexpr PageFile k_files[] = {\n")
foreach(entry ${files})
    string(REPLACE "|" ";" parts "${entry}")  # no ';' in an entry: it would split
    list(GET parts 0 name)
    list(GET parts 1 path)
    list(GET parts 2 type)
    file(READ "${DIR}/${name}" body)
    string(FIND "${body}" ")loom_page" clash)
    if(NOT clash EQUAL -1)
        message(FATAL_ERROR "${name} holds the literal's delimiter )loom_page")
    endif()
    string(APPEND text "    {\"${path}\", \"${type}", "; charset=utf-8\",\n")
    string(APPEND text "     R\"loom_page(${body})loom_page\"},\n")
endforeach()
string(APPEND text "};\n}  // namespace\n\nstd::span<const PageFile> page_files() {\n")
string(APPEND text "    return k_files;\n}\n\n}  // namespace loom::serve\n")
file(WRITE "${OUT}" "${text}")
