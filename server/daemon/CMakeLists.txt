# The daemon behind `alad serve`: the SQLite store, the scheduler that drives the core, the HTTP
# API and the event stream. A static library so that tests/server can link it without main().
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(CLI11 2 CONFIG REQUIRED)  # serve's flags (serve_options.cpp)
# Debian ships cpp-httplib compiled (not header-only); its pkg-config file carries the macros the
# library was built with, which change the layout of its classes, so they must be used here too.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# Migrations are compiled into the binary, so the daemon never looks for SQL files at run time.
# List them here in order; the number in the file name is the schema version it produces.
set(ALA_MIGRATIONS
  ${PROJECT_SOURCE_DIR}/migrations/0001_init.sql
)
string(REPLACE ";" "|" ala_migrations_arg "${ALA_MIGRATIONS}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_migrations.cpp
  COMMAND ${CMAKE_COMMAND} "-DSOURCES=${ala_migrations_arg}"
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_migrations.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake
  DEPENDS ${ALA_MIGRATIONS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake
  COMMENT "Embedding database migrations"
  VERBATIM)

add_library(ala_daemon STATIC
  api.cpp
  api_openapi.cpp
  api_error.cpp
  database.cpp
  event_stream.cpp
  http_server.cpp
  metrics.cpp
  schema.cpp
  scheduler.cpp
  serve_command.cpp
  serve_options.cpp
  static_files.cpp
  store.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_migrations.cpp
)
# server/ is the include root ("daemon/serve_command.hpp"), for main.cpp and the tests.
target_include_directories(ala_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(ala_daemon PRIVATE
  ALA_SOURCE_WEB_DIR="${PROJECT_SOURCE_DIR}/web/dist")
# Public: the daemon's headers speak nlohmann::json and the core's types.
target_link_libraries(ala_daemon
  PUBLIC ala::core nlohmann_json::nlohmann_json
  PRIVATE spdlog::spdlog SQLite::SQLite3 PkgConfig::HTTPLIB CLI11::CLI11 ala_openapi
          ala_warnings)
