# Studies: variants x seeds as one object (parse, seeding, expansion to jobs) and their result
# (solve rates, Wilson intervals, Fisher's exact test). Pure code without I/O, shared by
# `alad study` and the daemon.
add_library(ala_study STATIC
  config_merge.cpp
  proportions.cpp
  study.cpp
  study_result.cpp
)
target_include_directories(ala_study PUBLIC ..)
# Public: study.hpp holds JobConfig values and speaks nlohmann::json.
target_link_libraries(ala_study PUBLIC ala::core PRIVATE ala_warnings)
