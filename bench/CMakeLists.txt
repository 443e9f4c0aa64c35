find_package(benchmark REQUIRED)

add_executable(evaluation_bench evaluation_bench.cpp)
target_include_directories(evaluation_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_compile_definitions(evaluation_bench PRIVATE
  ALA_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(evaluation_bench PRIVATE ala::core benchmark::benchmark ala_warnings)

# The store's cost per generation, SQLite against PostgreSQL (scripts/bench-scaling).
if(ALA_BUILD_SERVER)
  add_executable(store_bench store_bench.cpp)
  target_link_libraries(store_bench PRIVATE ala_daemon benchmark::benchmark ala_warnings)
endif()
