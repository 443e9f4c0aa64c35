# alad: the command line (train, evaluate, study) and the daemon (serve).
find_package(nlohmann_json 3 REQUIRED)

# Studies (variants x seeds): pure code shared by the command line and the daemon.
add_subdirectory(study)
# The generation records as CSV: also shared by both.
add_subdirectory(csv)

# The command line: subcommands that drive the core without a server.
find_package(CLI11 2 CONFIG REQUIRED)  # the command-line parser (Debian: libcli11-dev)

add_library(ala_cli STATIC
  cli/usage_error.cpp
  cli/input_files.cpp
  cli/progress.cpp
  cli/job_output.cpp
  cli/train_command.cpp
  cli/evaluate_command.cpp
  cli/study_command.cpp
  cli/worlds_command.cpp
)
target_include_directories(ala_cli PUBLIC .)
target_link_libraries(ala_cli PUBLIC ala::core CLI11::CLI11 PRIVATE ala_study ala_csv ala_warnings)

# docs/openapi.yaml compiled in as JSON, which the daemon serves: see openapi/CMakeLists.txt.
add_subdirectory(openapi)
# The daemon (serve): see daemon/CMakeLists.txt.
add_subdirectory(daemon)

# alad --version: the project's version and the commit CMake was configured from.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/ala_version.hpp @ONLY)
add_executable(alad main.cpp)
target_include_directories(alad PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(alad PRIVATE ala_cli ala_daemon ala_warnings)
install(TARGETS alad RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
