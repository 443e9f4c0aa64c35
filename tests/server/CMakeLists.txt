# Unit tests of the daemon without sockets: the store on real SQLite files in temporary
# folders, the routes through plain request and response values.
ala_test(daemon_schema_test schema_test.cpp LIBS ala_daemon)
ala_test(daemon_store_test store_test.cpp LIBS ala_daemon)
ala_test(daemon_api_test api_test.cpp LIBS ala_daemon)
ala_test(daemon_scheduler_test scheduler_test.cpp LIBS ala_daemon)
ala_test(daemon_serve_options_test serve_options_test.cpp LIBS ala_daemon)
