# Compiler flags shared by every project target.
#
#   tt_project_code(<target>)   warnings-as-errors set for all project code (also tests, tools)
#   tt_control_path(<target>)   + no exceptions, no RTTI, EIGEN_NO_MALLOC, stack-usage output
#   tt_host_tool(<target>)      host-only tooling: warnings, exceptions allowed
#
# Control-path libraries are firmware/, solver/, drivers/, base/ and the target boards.

set(TT_WARNINGS
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wdouble-promotion -Wshadow
  -Wcast-align -Wnull-dereference -Wformat=2 -Werror)

function(tt_project_code target)
  get_target_property(_type ${target} TYPE)
  if(_type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  target_compile_options(${target} PRIVATE ${TT_WARNINGS})
  # IEEE semantics as written: no fused multiply-add contraction (GCC's default for C++ is
  # -ffp-contract=fast, which fuses on aarch64 and Cortex-M7 but not on baseline x86-64), so
  # float results do not depend on the target's FMA unit.
  target_compile_options(${target} PRIVATE -ffp-contract=off)
endfunction()

function(tt_control_path target)
  get_target_property(_type ${target} TYPE)
  if(_type STREQUAL "INTERFACE_LIBRARY")
    target_compile_definitions(${target} INTERFACE EIGEN_NO_MALLOC)
    return()
  endif()
  tt_project_code(${target})
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics>
    $<$<CXX_COMPILER_ID:GNU>:-fstack-usage -fcallgraph-info=su>)
  target_compile_definitions(${target} PUBLIC EIGEN_NO_MALLOC)
  set_property(TARGET ${target} PROPERTY TT_CONTROL_PATH ON)
endfunction()

function(tt_host_tool target)
  tt_project_code(${target})
endfunction()
