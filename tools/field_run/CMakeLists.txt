# tools/field_run: the closed-loop field run (plant + controller-under-test + metrics) and its
# CLI. Host-only. The firmware App is wired in when firmware/include/firmware/app.hpp exists.
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

set(_fr_src src/run.cpp src/baseline.cpp src/output.cpp src/audit_common.cpp)
if(EXISTS ${PROJECT_SOURCE_DIR}/firmware/include/firmware/app.hpp AND TARGET tt::firmware)
  list(APPEND _fr_src src/firmware_adapter.cpp src/audit_firmware.cpp)
  set(_fr_fw tt::firmware tt::board)
else()
  list(APPEND _fr_src src/firmware_absent.cpp)
  set(_fr_fw)
endif()
add_library(tt_field_run STATIC ${_fr_src})
add_library(tt::field_run ALIAS tt_field_run)
target_include_directories(tt_field_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tt_field_run PUBLIC tt::plant tt::course tt::metrics tt::scenario fmt::fmt
                      nlohmann_json::nlohmann_json PRIVATE ${_fr_fw})
tt_host_tool(tt_field_run)

add_executable(field_run src/main.cpp)
target_link_libraries(field_run PRIVATE tt::field_run CLI11::CLI11)
tt_host_tool(field_run)
