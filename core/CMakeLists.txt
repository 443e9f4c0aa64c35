find_package(nlohmann_json 3 REQUIRED)

add_library(ala_core
  src/breeding.cpp
  src/checkpoint.cpp
  src/cma_es.cpp
  src/config.cpp
  src/generation_stats.cpp
  src/ga_plus.cpp
  src/mutation_gap_table.cpp
  src/normal_ziggurat.cpp
  src/genome_file.cpp
  src/job.cpp
  src/life_record.cpp
  src/network_shape.cpp
  src/optimiser.cpp
  src/optimiser_config.cpp
  src/population_evaluator.cpp
  src/reference_life.cpp
  src/run.cpp
  src/senses.cpp
  src/snes.cpp
  src/survival_bound.cpp
  src/thread_pool.cpp
  src/environment.cpp
  src/trial.cpp
  src/variable_config.cpp
  src/world.cpp
  src/world_generator.cpp
  src/world_resample.cpp
)
add_library(ala::core ALIAS ala_core)
target_include_directories(ala_core PUBLIC include)
# Public: the configuration, genome and statistics headers speak nlohmann::json.
target_link_libraries(ala_core PUBLIC nlohmann_json::nlohmann_json PRIVATE ala_warnings)
# Public: the core's headers hold inline arithmetic, and every target that lives agents (tests,
# benchmarks, alad) must round exactly as the core does.
target_link_libraries(ala_core PUBLIC ala_determinism)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Private: only cma_es.cpp decomposes covariance matrices; no public header names Eigen.
target_link_libraries(ala_core PRIVATE Eigen3::Eigen)
find_package(Threads REQUIRED)
target_link_libraries(ala_core PUBLIC Threads::Threads)
