# The generation records as CSV, for `alad train --csv` and the daemon's /stats?format=csv.
add_library(ala_csv STATIC generation_csv.cpp)
target_include_directories(ala_csv PUBLIC ..)
# Public: generation_csv.hpp speaks the core's GenerationStats.
target_link_libraries(ala_csv PUBLIC ala::core PRIVATE nlohmann_json::nlohmann_json ala_warnings)
