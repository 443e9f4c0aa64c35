find_package(benchmark REQUIRED)

add_executable(evaluation_bench evaluation_bench.cpp)
target_include_directories(evaluation_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_compile_definitions(evaluation_bench PRIVATE
  ALA_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(evaluation_bench PRIVATE ala::core benchmark::benchmark ala_warnings)

# The cost of breeding a generation, and of the draws ga_plus makes.
add_executable(breeding_bench breeding_bench.cpp)
target_link_libraries(breeding_bench PRIVATE ala::core benchmark::benchmark ala_warnings)

# The optimiser race against pagmo2 (scripts/race): built when Debian's libpagmo-dev is there.
find_package(pagmo CONFIG QUIET)
if(pagmo_FOUND)
  add_executable(optimiser_race optimiser_race.cpp)
  target_link_libraries(optimiser_race PRIVATE ala::core Pagmo::pagmo ala_warnings)
else()
  message(STATUS "pagmo2 not found (Debian: libpagmo-dev): the optimiser race is not built")
endif()

# The store's cost per generation, SQLite against PostgreSQL (scripts/bench-scaling).
if(ALA_BUILD_SERVER)
  add_executable(store_bench store_bench.cpp)
  target_link_libraries(store_bench PRIVATE ala_daemon benchmark::benchmark ala_warnings)
endif()
