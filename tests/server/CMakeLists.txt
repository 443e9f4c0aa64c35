# Unit tests of the daemon without sockets: the store on real SQLite files in temporary
# folders, the routes through plain request and response values.
ala_test(server_schema_test schema_test.cpp LIBS ala_daemon)
ala_test(server_store_test store_test.cpp LIBS ala_daemon)
ala_test(server_job_lifecycle_test job_lifecycle_test.cpp LIBS ala_daemon)
ala_test(server_api_test api_test.cpp LIBS ala_daemon)
ala_test(server_scheduler_test scheduler_test.cpp LIBS ala_daemon)
ala_test(server_serve_options_test serve_options_test.cpp LIBS ala_daemon)
ala_test(server_request_head_test request_head_test.cpp LIBS ala_daemon)
ala_test(server_storage_health_test storage_health_test.cpp LIBS ala_daemon)
ala_test(server_etag_test etag_test.cpp LIBS ala_daemon)
ala_test(server_generation_csv_test generation_csv_test.cpp LIBS ala_csv)
# The PostgreSQL store on a real server that the test starts itself (skipped, saying why, where
# PostgreSQL is not installed).
ala_test(server_postgres_store_test postgres_store_test.cpp LIBS ala_daemon)
target_compile_definitions(server_postgres_store_test PRIVATE
  ALA_TEMP_POSTGRES="${PROJECT_SOURCE_DIR}/tests/postgres/temp-postgres")
# Studies in the PostgreSQL store, on one node and shared by two.
ala_test(server_postgres_study_store_test postgres_study_store_test.cpp LIBS ala_daemon)
target_compile_definitions(server_postgres_study_store_test PRIVATE
  ALA_TEMP_POSTGRES="${PROJECT_SOURCE_DIR}/tests/postgres/temp-postgres")
# The JobStore contract: the same typed tests over the SQLite and the PostgreSQL store.
ala_test(server_job_store_contract_test job_store_contract_test.cpp LIBS ala_daemon)
target_compile_definitions(server_job_store_contract_test PRIVATE
  ALA_TEMP_POSTGRES="${PROJECT_SOURCE_DIR}/tests/postgres/temp-postgres")
