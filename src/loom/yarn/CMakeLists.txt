add_library(loom_yarn STATIC
    weave_draft.cpp  weave_draft.h
)
target_link_libraries(loom_yarn PUBLIC loom_math loom_core PRIVATE loom_warnings)
