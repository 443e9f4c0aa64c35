# The daemon behind `alad serve`, in layers (docs/architecture.md): model/ (status, job events),
# store/ (the JobStore interface; sqlite/ its SQLite implementation, postgres/ its PostgreSQL one), jobs/ (the scheduler that
# drives the core, the event hub and stream, metrics), http/ (transport, router, routes, views),
# and serve_command, which wires them. A static library so that tests/server can link it without
# main().
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(CLI11 2 CONFIG REQUIRED)  # serve's flags (serve_options.cpp)
# Debian ships cpp-httplib compiled (not header-only); its pkg-config file carries the macros the
# library was built with, which change the layout of its classes, so they must be used here too.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# The PostgreSQL store (store/postgres/): libpqxx 6.4 from Debian, over libpq.
pkg_check_modules(PQXX REQUIRED IMPORTED_TARGET libpqxx)

# Migrations are compiled into the binary, so the daemon never looks for SQL files at run time.
# List them here in order; the number in the file name is the schema version it produces.
set(ALA_MIGRATIONS
  ${PROJECT_SOURCE_DIR}/migrations/0001_init.sql
  ${PROJECT_SOURCE_DIR}/migrations/0002_generation_events_by_reference.sql
  ${PROJECT_SOURCE_DIR}/migrations/0003_studies.sql
  ${PROJECT_SOURCE_DIR}/migrations/0004_test_stats.sql
  ${PROJECT_SOURCE_DIR}/migrations/0005_idempotency_responses.sql
)
string(REPLACE ";" "|" ala_migrations_arg "${ALA_MIGRATIONS}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_migrations.cpp
  COMMAND ${CMAKE_COMMAND} "-DSOURCES=${ala_migrations_arg}"
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_migrations.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/store/embed_migrations.cmake
  DEPENDS ${ALA_MIGRATIONS} ${CMAKE_CURRENT_SOURCE_DIR}/store/embed_migrations.cmake
  COMMENT "Embedding database migrations"
  VERBATIM)

# The PostgreSQL store's migrations (migrations/postgres/), embedded the same way.
set(ALA_POSTGRES_MIGRATIONS
  ${PROJECT_SOURCE_DIR}/migrations/postgres/0001_init.sql
  ${PROJECT_SOURCE_DIR}/migrations/postgres/0002_idempotency_responses.sql
  ${PROJECT_SOURCE_DIR}/migrations/postgres/0003_studies.sql
  ${PROJECT_SOURCE_DIR}/migrations/postgres/0004_test_stats.sql
)
string(REPLACE ";" "|" ala_pg_migrations_arg "${ALA_POSTGRES_MIGRATIONS}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_postgres_migrations.cpp
  COMMAND ${CMAKE_COMMAND} "-DSOURCES=${ala_pg_migrations_arg}"
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_postgres_migrations.cpp
          -DFUNCTION=embedded_postgres_migrations -DHEADER=daemon/store/postgres/postgres_schema.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/store/embed_migrations.cmake
  DEPENDS ${ALA_POSTGRES_MIGRATIONS} ${CMAKE_CURRENT_SOURCE_DIR}/store/embed_migrations.cmake
  COMMENT "Embedding PostgreSQL migrations"
  VERBATIM)

add_library(ala_daemon STATIC
  http/api.cpp
  http/api_error.cpp
  http/ceiling_routes.cpp
  http/connection_gate.cpp
  http/etag.cpp
  http/genome_routes.cpp
  http/health_routes.cpp
  http/http_server.cpp
  http/job_routes.cpp
  http/listener.cpp
  http/request_head.cpp
  http/meta_routes.cpp
  http/request_parsing.cpp
  http/router.cpp
  http/static_files.cpp
  http/stats_routes.cpp
  http/study_routes.cpp
  http/study_views.cpp
  http/task_pool.cpp
  http/views.cpp
  jobs/event_hub.cpp
  jobs/event_stream.cpp
  jobs/histogram.cpp
  jobs/metrics.cpp
  jobs/scheduler.cpp
  model/job_event.cpp
  model/status.cpp
  serve_command.cpp
  serve_options.cpp
  store/config_cache.cpp
  store/job_lifecycle.cpp
  store/study_cache.cpp
  store/study_records.cpp
  store/sqlite/database.cpp
  store/sqlite/schema.cpp
  store/sqlite/sqlite_genomes.cpp
  store/sqlite/sqlite_idempotency.cpp
  store/sqlite/sqlite_jobs.cpp
  store/sqlite/sqlite_progress.cpp
  store/sqlite/sqlite_queue.cpp
  store/sqlite/sqlite_session.cpp
  store/sqlite/sqlite_stats_events.cpp
  store/sqlite/sqlite_store.cpp
  store/sqlite/sqlite_studies.cpp
  store/sqlite/sqlite_values.cpp
  store/sqlite/storage_health.cpp
  store/sqlite/study_sql.cpp
  store/postgres/lease_keeper.cpp
  store/postgres/postgres_notifications.cpp
  store/postgres/postgres_schema.cpp
  store/postgres/postgres_genomes.cpp
  store/postgres/postgres_idempotency.cpp
  store/postgres/postgres_jobs.cpp
  store/postgres/postgres_progress.cpp
  store/postgres/postgres_queue.cpp
  store/postgres/postgres_session.cpp
  store/postgres/postgres_stats_events.cpp
  store/postgres/postgres_store.cpp
  store/postgres/postgres_study_store.cpp
  store/postgres/postgres_values.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_migrations.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_postgres_migrations.cpp
)
# server/ is the include root ("daemon/serve_command.hpp"), for main.cpp and the tests.
target_include_directories(ala_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# ala_version.hpp (server/CMakeLists.txt), for /api/v1/version and ala_build_info.
target_include_directories(ala_daemon PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/..)
target_compile_definitions(ala_daemon PRIVATE
  ALA_SOURCE_WEB_DIR="${PROJECT_SOURCE_DIR}/web/dist")
# Public: the daemon's headers speak nlohmann::json and the core's types.
target_link_libraries(ala_daemon
  PUBLIC ala::core ala_study nlohmann_json::nlohmann_json PkgConfig::PQXX
  PRIVATE spdlog::spdlog SQLite::SQLite3 PkgConfig::HTTPLIB CLI11::CLI11 ala_openapi ala_csv
          ala_warnings)
