# base: dependency-free building blocks shared by every layer (fixed point, timing probes).
# Header-only, no OS, no heap; the only headers used are <cstdint> and <limits>.
add_library(tt_base INTERFACE)
add_library(tt::base ALIAS tt_base)
target_include_directories(tt_base INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(tt_base INTERFACE cxx_std_17)
tt_control_path(tt_base)
