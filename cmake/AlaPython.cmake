# ala_python_with(VAR MODULE...): sets VAR to a Python 3 interpreter that can import every
# MODULE. FindPython3's choice comes first (the first python3 on PATH, which may be a pyenv or a
# virtualenv without them), then Debian's /usr/bin/python3, where scripts/bootstrap installs
# python3-yaml and python3-jsonschema. Fails, naming the Debian packages, when neither can.
function(ala_python_with var)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(imports "")
  foreach(module IN LISTS ARGN)
    string(APPEND imports "import ${module}\n")
  endforeach()
  foreach(candidate IN ITEMS ${Python3_EXECUTABLE} /usr/bin/python3)
    if(EXISTS ${candidate})
      execute_process(COMMAND ${candidate} -c "${imports}" RESULT_VARIABLE failed
                      OUTPUT_QUIET ERROR_QUIET)
      if(NOT failed)
        set(${var} ${candidate} PARENT_SCOPE)
        return()
      endif()
    endif()
  endforeach()
  message(FATAL_ERROR "no Python 3 here imports ${ARGN}: install python3-yaml and "
                      "python3-jsonschema (scripts/bootstrap does)")
endfunction()
