find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli_black_box COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py
         $<TARGET_FILE:alad>)
add_test(NAME cli_study_black_box COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/study_test.py
         $<TARGET_FILE:alad>)
