find_package(nlohmann_json 3 REQUIRED)

add_library(ala_core
  src/agent/senses.cpp
  src/agent/variable_config.cpp
  src/config/config.cpp
  src/config/job_optimiser.cpp
  src/config/labels.cpp
  src/config/training_worlds.cpp
  src/evolve/breeding.cpp
  src/evolve/cma_es.cpp
  src/evolve/ga_plus.cpp
  src/evolve/mutation_gap_table.cpp
  src/evolve/optimiser.cpp
  src/evolve/optimiser_config.cpp
  src/evolve/snes.cpp
  src/input/json_fields.cpp
  src/life/environment.cpp
  src/life/life_record.cpp
  src/life/population_evaluator.cpp
  src/life/reference_life.cpp
  src/life/sense_tables.cpp
  src/life/survival_bound.cpp
  src/life/trial.cpp
  src/network/network_shape.cpp
  src/random/normal_ziggurat.cpp
  src/run/checkpoint.cpp
  src/run/generation_stats.cpp
  src/run/genome_file.cpp
  src/run/job.cpp
  src/run/run.cpp
  src/run/thread_pool.cpp
  src/world/world.cpp
  src/world/world_generator.cpp
  src/world/world_resample.cpp
)
add_library(ala::core ALIAS ala_core)
target_include_directories(ala_core PUBLIC include)
# Private: the core's internal headers (network/activation.hpp), named from src/ by concern.
target_include_directories(ala_core PRIVATE src)
# Public: the configuration, genome and statistics headers speak nlohmann::json.
target_link_libraries(ala_core PUBLIC nlohmann_json::nlohmann_json PRIVATE ala_warnings)
# The core converts between number types only where it says so: -Wconversion holds at zero
# warnings in it with GCC 12 and clang 14, portable and native (its sign half is left out: every
# int(v.size()) would trip it). The daemon's code is not held to it yet.
target_compile_options(ala_core PRIVATE -Wconversion -Wno-sign-conversion)
# Public: the core's headers hold inline arithmetic, and every target that lives agents (tests,
# benchmarks, alad) must round exactly as the core does.
target_link_libraries(ala_core PUBLIC ala_determinism)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Private: only cma_es.cpp decomposes covariance matrices; no public header names Eigen.
target_link_libraries(ala_core PRIVATE Eigen3::Eigen)
find_package(Threads REQUIRED)
target_link_libraries(ala_core PUBLIC Threads::Threads)
