# alad: the command line (train, evaluate) and the daemon (serve).
find_package(nlohmann_json 3 REQUIRED)

# The command line: subcommands that drive the core without a server.
add_library(ala_cli STATIC
  cli/arguments.cpp
  cli/input_files.cpp
  cli/progress.cpp
  cli/train_command.cpp
  cli/evaluate_command.cpp
)
target_include_directories(ala_cli PUBLIC .)
target_link_libraries(ala_cli PUBLIC ala::core PRIVATE ala_warnings)

# docs/openapi.yaml compiled in as JSON, which the daemon serves: see openapi/CMakeLists.txt.
add_subdirectory(openapi)
# The daemon (serve): see daemon/CMakeLists.txt.
add_subdirectory(daemon)

add_executable(alad main.cpp)
target_link_libraries(alad PRIVATE ala_cli ala_daemon ala_warnings)
install(TARGETS alad RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
