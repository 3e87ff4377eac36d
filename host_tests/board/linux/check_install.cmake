# DESTDIR=<staging root> cmake --install, then check what a PLC image receives.
file(REMOVE_RECURSE ${STAGE})
execute_process(COMMAND ${CMAKE_COMMAND} -E env DESTDIR=${STAGE}
                        ${CMAKE_COMMAND} --install ${BUILD_DIR} --component plc
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc}): ${out} ${err}")
endif()
foreach(f ${BINDIR}/tt_io_monitor ${PREFIX}/lib/systemd/system/tt-steering.service
          ${SYSCONFDIR}/tt-steering/steering.conf)
  if(NOT EXISTS ${STAGE}${f})
    message(FATAL_ERROR "missing in staging root: ${f}")
  endif()
endforeach()
file(READ ${STAGE}${PREFIX}/lib/systemd/system/tt-steering.service text)
foreach(want "ExecStart=${BINDIR}/tt_steering --config ${SYSCONFDIR}/tt-steering/steering.conf"
             "${BINDIR}/tt_io_monitor --check-config ${SYSCONFDIR}/tt-steering/steering.conf" "restart-ms")
  string(FIND "${text}" "${want}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "unit file lacks '${want}'")
  endif()
endforeach()
string(FIND "${text}" "@CMAKE" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "unit file has unsubstituted variables")
endif()
# The installed configuration is valid as shipped.
execute_process(COMMAND ${EMULATOR} ${STAGE}${BINDIR}/tt_io_monitor --check-config ${STAGE}${SYSCONFDIR}/tt-steering/steering.conf
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "installed config rejected (${rc}): ${out} ${err}")
endif()
message(STATUS "staging root ok: ${STAGE}")
