# docs/openapi.yaml: Redocly's lint, and a client generated from it (openapi-typescript types,
# openapi-fetch) that submits a job to the real alad and reads its best genome. Both run npm
# scripts of tools/openapi, whose packages scripts/bootstrap --tests installs (npm ci).
find_program(ALA_NPM npm)
if(NOT ALA_NPM)
  message(WARNING "npm not found: the openapi_lint and openapi_client tests are left out")
  return()
endif()
set(ala_openapi_tools ${PROJECT_SOURCE_DIR}/tools/openapi)
if(NOT EXISTS ${ala_openapi_tools}/node_modules)
  message(WARNING "tools/openapi/node_modules is missing: run scripts/bootstrap --tests (npm ci there)")
endif()
add_test(NAME openapi_lint COMMAND ${ALA_NPM} run --silent lint
         WORKING_DIRECTORY ${ala_openapi_tools})
add_test(NAME openapi_client COMMAND ${ALA_NPM} test --silent
         WORKING_DIRECTORY ${ala_openapi_tools})
set_tests_properties(openapi_client PROPERTIES ENVIRONMENT "ALAD=$<TARGET_FILE:alad>"
                     TIMEOUT 180 LABELS blackbox)

# The dashboard's API client (web/src/api.js) and the study page, type-checked against types
# generated from docs/openapi.yaml: a call of a path, method, parameter, header or body field the
# spec lacks, or a read of an answer's field it does not describe, fails (web: npm run typecheck;
# its packages come from web/'s npm ci, which scripts/bootstrap runs).
set(ala_web ${PROJECT_SOURCE_DIR}/web)
if(NOT EXISTS ${ala_web}/node_modules)
  message(WARNING "web/node_modules is missing: run scripts/bootstrap (npm ci there)")
endif()
add_test(NAME web_api_types COMMAND ${ALA_NPM} run --silent typecheck
         WORKING_DIRECTORY ${ala_web})
