add_library(ala_test_support INTERFACE)
target_include_directories(ala_test_support INTERFACE .)
target_compile_definitions(ala_test_support INTERFACE
  ALA_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

ala_test(world_test world_test.cpp LIBS ala::core)
ala_test(life_test life_test.cpp LIBS ala::core ala_test_support)
ala_test(evaluator_agreement_test evaluator_agreement_test.cpp LIBS ala::core ala_test_support)
ala_test(config_test config_test.cpp LIBS ala::core)
ala_test(genome_file_test genome_file_test.cpp LIBS ala::core)
ala_test(breeding_test breeding_test.cpp LIBS ala::core)
ala_test(run_test run_test.cpp LIBS ala::core)
ala_test(job_determinism_test job_determinism_test.cpp LIBS ala::core)
ala_test(checkpoint_test checkpoint_test.cpp LIBS ala::core)
ala_test(thread_pool_test thread_pool_test.cpp LIBS ala::core)

# Not a test: regenerates tests/data/evolved_population.bin (see the file's header).
add_executable(make_evolved_population make_evolved_population.cpp)
target_link_libraries(make_evolved_population PRIVATE ala::core ala_warnings)
ala_test(evolution_strategy_test evolution_strategy_test.cpp LIBS ala::core)
ala_test(ga_plus_test ga_plus_test.cpp LIBS ala::core)
ala_test(optimiser_job_test optimiser_job_test.cpp LIBS ala::core)
ala_test(optimiser_config_test optimiser_config_test.cpp LIBS ala::core)
