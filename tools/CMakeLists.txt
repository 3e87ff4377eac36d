# tools/: host-only programs (plant simulator, scenario loader, field-run CLI, report,
# decoders). May allocate and use the standard library; never part of a target build.
file(GLOB _tool_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d IN LISTS _tool_dirs)
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
