# The audit tools themselves (host only): synthetic call graphs with recursion, unbounded
# frames and unresolved indirect calls must fail; a clean graph must give the exact bound.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME tools.audit.stack_audit
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_stack_audit.py ${CMAKE_SOURCE_DIR}/tools/audit)
set_tests_properties(tools.audit.stack_audit PROPERTIES LABELS "unit;tools")
