# The black-box suite: starts the real `alad serve` on a free port with a fresh database and
# talks HTTP to it (Python 3 standard library only).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME blackbox_daemon
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/daemon_test.py
          --alad $<TARGET_FILE:alad> -v)
set_tests_properties(blackbox_daemon PROPERTIES TIMEOUT 600 LABELS blackbox)

# The checker that daemon_test.py runs on every response, tested on hand-made responses.
add_test(NAME openapi_response_checker
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/openapi_check_test.py -v)
