# The black-box suite: starts the real `alad serve` on a free port with a fresh database and
# talks HTTP to it (Python 3's standard library), checking every response against
# docs/openapi.yaml (openapi_check.py: PyYAML and jsonschema).
ala_python_with(ALA_PYTHON_CHECK yaml jsonschema)
add_test(NAME blackbox_daemon
  COMMAND ${ALA_PYTHON_CHECK} ${CMAKE_CURRENT_SOURCE_DIR}/daemon_test.py
          --alad $<TARGET_FILE:alad> -v)
set_tests_properties(blackbox_daemon PROPERTIES TIMEOUT 600 LABELS blackbox)

# The checker that daemon_test.py runs on every response, tested on hand-made responses.
add_test(NAME openapi_response_checker
  COMMAND ${ALA_PYTHON_CHECK} ${CMAKE_CURRENT_SOURCE_DIR}/openapi_check_test.py -v)
