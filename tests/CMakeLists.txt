find_package(GTest REQUIRED)

# ala_test(NAME SOURCES... [LIBS ...]): one GoogleTest executable named after its concern,
# registered with CTest test by test, each test labelled NAME (so that `ctest -L NAME` runs one
# executable's tests, as scripts/test-sanitizers does).
function(ala_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main ala_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "ALA_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS ${name})
endfunction()
include(GoogleTest)

# The #include graph: no cycle, each concern of the core within what it may use, no I/O in the
# core (docs/architecture.md, "What may include what"). It reads the sources, so it needs no build.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME include_graph
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-includes ${PROJECT_SOURCE_DIR})

# The C++ sources as .clang-format lays them out (scripts/check-format, Debian's clang-format 14,
# which scripts/bootstrap --tests installs; another version may lay some lines out otherwise).
add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format)

add_subdirectory(core)
if(ALA_BUILD_SERVER)
  add_subdirectory(cli)
  add_subdirectory(server)
  add_subdirectory(blackbox)
  add_subdirectory(study)
  add_subdirectory(openapi)
  add_subdirectory(client)
endif()
