cmake_minimum_required(VERSION 3.25)
project(ala VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ALA_NATIVE "Optimise for the build machine's instruction set (-march=native)" OFF)
option(ALA_BUILD_TESTS "Build the tests" ON)
option(ALA_BUILD_BENCH "Build the benchmarks" ON)
option(ALA_BUILD_SERVER "Build the alad executable" ON)
# CI (scripts/test) turns this on, so that a new warning fails the build.
option(ALA_WERROR "Treat compiler warnings as errors" OFF)

# ala_warnings: the warnings every target of ours is built with (zero of them, kept so by
# ALA_WERROR). Linked privately: it says how our code is checked, not how it computes.
add_library(ala_warnings INTERFACE)
target_compile_options(ala_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(ALA_WERROR)
  target_compile_options(ala_warnings INTERFACE -Werror)
endif()

# ala_determinism: how every target that computes lives must round. The portable default runs on
# any x86-64; ALA_NATIVE builds for this machine's own instruction set. Both give bit-identical
# lives because contraction of a*b+c into FMA is switched off everywhere, so every build rounds
# the same way. ala::core links it publicly, so everything that lives agents inherits it.
add_library(ala_determinism INTERFACE)
target_compile_options(ala_determinism INTERFACE -ffp-contract=off)
if(ALA_NATIVE)
  target_compile_options(ala_determinism INTERFACE -march=native)
endif()

# The commit alad was configured from, for `alad --version`; a tree without git (the container's
# build context) gives "unknown" unless -DALA_GIT_COMMIT=... says it.
if(NOT DEFINED ALA_GIT_COMMIT)
  find_package(Git QUIET)
  set(ALA_GIT_COMMIT unknown)
  if(GIT_FOUND)
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE ala_git_commit OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE ala_git_result ERROR_QUIET)
    if(ala_git_result EQUAL 0 AND ala_git_commit)
      set(ALA_GIT_COMMIT ${ala_git_commit})
    endif()
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(AlaSanitize)
include(AlaPython)
include(GNUInstallDirs)
add_subdirectory(core)
if(ALA_BUILD_SERVER)
  add_subdirectory(server)
endif()
if(ALA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ALA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ALA_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

# The dashboard's built assets (scripts/bootstrap runs `npm ci && npm run build` in web/), where
# `alad serve` looks for them beside its binary: PREFIX/share/ala/web.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/dist/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ala/web
        OPTIONAL)
