# The Python client (clients/python, package `ala`): its tests against the real alad, its route
# table and models against docs/openapi.yaml, `pip install` of it into a fresh virtual
# environment, and the example notebook executed (examples/notebook.ipynb).
#
# Debian's python3 first: scripts/bootstrap installs pandas, venv, wheel and jupyter for it (the
# first python3 on PATH may be a pyenv without them).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(ALA_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ALA_DEBIAN_PYTHON)
  set(ALA_DEBIAN_PYTHON ${Python3_EXECUTABLE})
endif()
set(ala_client ${PROJECT_SOURCE_DIR}/clients/python)

add_test(NAME client_python
  COMMAND ${ALA_DEBIAN_PYTHON} ${ala_client}/tests/client_test.py --alad $<TARGET_FILE:alad>)
set_tests_properties(client_python PROPERTIES TIMEOUT 180 LABELS blackbox)

ala_python_with(ALA_PYTHON_YAML yaml)
add_test(NAME client_python_spec
  COMMAND ${ALA_PYTHON_YAML} ${ala_client}/tests/spec_test.py
          --spec ${PROJECT_SOURCE_DIR}/docs/openapi.yaml)

# The package installs offline with the setuptools and wheel Debian has (python3-venv,
# python3-wheel; --no-build-isolation), as clients/python/README.md says.
add_test(NAME client_python_install
  COMMAND ${ALA_DEBIAN_PYTHON} ${ala_client}/tests/install_test.py --alad $<TARGET_FILE:alad>)
set_tests_properties(client_python_install PROPERTIES TIMEOUT 180)

# The notebook, run top to bottom by jupyter nbconvert against a daemon of its own. Needs
# Debian's jupyter-nbconvert, python3-ipykernel, python3-matplotlib and python3-pandas
# (scripts/bootstrap installs them); left out, saying so, where jupyter is missing.
find_program(ALA_JUPYTER jupyter)
if(ALA_JUPYTER)
  add_test(NAME client_notebook
    COMMAND ${ALA_DEBIAN_PYTHON} ${ala_client}/tests/notebook_test.py --alad $<TARGET_FILE:alad>
            --jupyter ${ALA_JUPYTER} --notebook ${PROJECT_SOURCE_DIR}/examples/notebook.ipynb)
  set_tests_properties(client_notebook PROPERTIES TIMEOUT 300 LABELS blackbox)
else()
  message(WARNING "jupyter not found: the client_notebook test is left out (scripts/bootstrap "
                  "installs jupyter-nbconvert)")
endif()
