add_library(loom_fit STATIC
    adam.cpp             adam.h
    azimuthal_curve.cpp  azimuthal_curve.h
    fitter.cpp           fitter.h
    levenberg_marquardt.cpp levenberg_marquardt.h
    models.cpp           models.h
    parameters.cpp       parameters.h
)
target_link_libraries(loom_fit PUBLIC loom_fiber loom_core PRIVATE loom_warnings)
