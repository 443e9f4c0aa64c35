# docs/openapi.yaml as JSON inside the binary (ala_openapi), converted at build time with Python
# and PyYAML (Debian: python3-yaml).
ala_python_with(ALA_PYTHON_YAML yaml)
set(ALA_OPENAPI_YAML ${PROJECT_SOURCE_DIR}/docs/openapi.yaml)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp
  COMMAND ${ALA_PYTHON_YAML} ${CMAKE_CURRENT_SOURCE_DIR}/yaml_to_json.py
          ${ALA_OPENAPI_YAML} ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp
  DEPENDS ${ALA_OPENAPI_YAML} ${CMAKE_CURRENT_SOURCE_DIR}/yaml_to_json.py
  COMMENT "Embedding docs/openapi.yaml as JSON"
  VERBATIM)
add_library(ala_openapi STATIC ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp)
# server/ is the include root ("openapi/openapi_document.hpp").
target_include_directories(ala_openapi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ala_openapi PRIVATE ala_warnings)
