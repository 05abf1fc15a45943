# engine: the rigid-body engine wrapper (ODE + libccd); the only module that
# includes <ode/ode.h>
add_library(burrow_engine STATIC engine.c engine_hull.c)
target_include_directories(burrow_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(burrow_engine PUBLIC burrow_core PRIVATE PkgConfig::ODE ccd m)
