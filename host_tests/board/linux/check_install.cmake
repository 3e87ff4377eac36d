# DESTDIR=<staging root> cmake --install, then check what a PLC image receives.
file(REMOVE_RECURSE ${STAGE})
execute_process(COMMAND ${CMAKE_COMMAND} -E env DESTDIR=${STAGE}
                        ${CMAKE_COMMAND} --install ${BUILD_DIR} --component plc
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc}): ${out} ${err}")
endif()
foreach(f ${BINDIR}/tt_io_monitor ${BINDIR}/tt_steering ${PREFIX}/lib/systemd/system/tt-steering.service
          ${SYSCONFDIR}/tt-steering/steering.conf ${SYSCONFDIR}/tt-steering/path.csv)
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
# Smoke test of the installed controller: it reads the installed configuration, finds the
# devices absent (no CAN, no UART, no IIO here), says so and exits with 3, never crashes; a
# missing configuration gives 2, bad arguments 1.
execute_process(COMMAND ${EMULATOR} ${STAGE}${BINDIR}/tt_steering --config ${STAGE}${SYSCONFDIR}/tt-steering/steering.conf
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc EQUAL 3 OR NOT err MATCHES "board: config [^\n]*steering.conf ok" OR NOT err MATCHES "tt_steering: cannot start: a device could not be opened")
  message(FATAL_ERROR "tt_steering without devices: expected exit 3 and a clear message, got ${rc}: ${out} ${err}")
endif()
execute_process(COMMAND ${EMULATOR} ${STAGE}${BINDIR}/tt_steering --config ${STAGE}/nonexistent.conf
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc EQUAL 2 OR NOT err MATCHES "configuration rejected")
  message(FATAL_ERROR "tt_steering without a configuration: expected exit 2, got ${rc}: ${err}")
endif()
execute_process(COMMAND ${EMULATOR} ${STAGE}${BINDIR}/tt_steering --bogus
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc EQUAL 1 OR NOT err MATCHES "usage")
  message(FATAL_ERROR "tt_steering with bad arguments: expected exit 1, got ${rc}: ${err}")
endif()
message(STATUS "staging root ok: ${STAGE}")
