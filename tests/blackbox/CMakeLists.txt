# The black-box suite: starts the real `alad serve` on a free port with a fresh database and
# talks HTTP to it (Python 3's standard library), checking every response against
# docs/openapi.yaml (openapi_check.py: PyYAML and jsonschema).
ala_python_with(ALA_PYTHON_CHECK yaml jsonschema)
add_test(NAME blackbox_daemon
  COMMAND ${ALA_PYTHON_CHECK} ${CMAKE_CURRENT_SOURCE_DIR}/daemon_test.py
          --alad $<TARGET_FILE:alad> -v)
set_tests_properties(blackbox_daemon PROPERTIES TIMEOUT 600 LABELS blackbox)
# Availability under pressure: slow clients, streams, a taken port, bursts, a bad disk.
add_test(NAME blackbox_pressure
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/pressure_test.py
          --alad $<TARGET_FILE:alad> -v)
set_tests_properties(blackbox_pressure PROPERTIES TIMEOUT 300 LABELS blackbox)
add_test(NAME blackbox_study
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/study_test.py
          --alad $<TARGET_FILE:alad> -v)
set_tests_properties(blackbox_study PROPERTIES TIMEOUT 600 LABELS blackbox)
# Several nodes on one PostgreSQL database that the suite starts itself (tests/postgres/
# temp-postgres); skipped, saying why, where PostgreSQL is not installed.
add_test(NAME blackbox_postgres
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/postgres_test.py
          --alad $<TARGET_FILE:alad> -v)
set_tests_properties(blackbox_postgres PROPERTIES TIMEOUT 600 LABELS blackbox)
# The faults of issue 24: smuggling, the token in the log, a taken port, parsing, the cost of an
# evaluation, held bodies in total, a PostgreSQL restart mid-run (skipped without PostgreSQL).
add_test(NAME blackbox_faults
  COMMAND ${ALA_PYTHON_CHECK} ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.py
          --alad $<TARGET_FILE:alad> -v)
set_tests_properties(blackbox_faults PROPERTIES TIMEOUT 300 LABELS blackbox)
# Extending a finished job: 100 generations extended to 300 equal 300 from the start.
add_test(NAME blackbox_extend
  COMMAND ${ALA_PYTHON_CHECK} ${CMAKE_CURRENT_SOURCE_DIR}/extend_test.py
          --alad $<TARGET_FILE:alad> -v)
set_tests_properties(blackbox_extend PROPERTIES TIMEOUT 600 LABELS blackbox)

# The checker that daemon_test.py runs on every response, tested on hand-made responses.
add_test(NAME openapi_response_checker
  COMMAND ${ALA_PYTHON_CHECK} ${CMAKE_CURRENT_SOURCE_DIR}/openapi_check_test.py -v)
