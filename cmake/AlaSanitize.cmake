# ALA_SANITIZE: build every target of the tree (core, daemon, tests, harnesses) under the named
# sanitizers, as `-fsanitize=` takes them: "address,undefined" or "thread" (docs/testing.md).
# Empty (the default) builds without. Applied to the whole directory tree, not to one target:
# a sanitizer must see every object that touches the memory it watches, and AddressSanitizer and
# ThreadSanitizer cannot be linked together.
#
# ALA_FUZZ (clang only): also instrument every object for libFuzzer's coverage
# (-fsanitize=fuzzer-no-link) and build the harnesses in fuzz/. Meant with
# ALA_SANITIZE=address,undefined, so that one build serves both the ASan suite and the fuzzers.
set(ALA_SANITIZE "" CACHE STRING
    "Sanitizers for every target (-fsanitize= list: address,undefined or thread); empty: none")
option(ALA_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; with ALA_SANITIZE)" OFF)

if(ALA_SANITIZE)
  if(ALA_SANITIZE MATCHES "address" AND ALA_SANITIZE MATCHES "thread")
    message(FATAL_ERROR "ALA_SANITIZE=${ALA_SANITIZE}: address and thread cannot be combined")
  endif()
  # Frame pointers and line tables for readable reports; no recovery, so that a finding of
  # UndefinedBehaviorSanitizer fails the test that hit it instead of scrolling past.
  # -O1, after the build type's -O3: instrumented code at -O3 takes several times as long to
  # compile, and the checks need no more. (Lives stay bit-identical: -ffp-contract=off and no
  # fast-math at every level.)
  add_compile_options(-fsanitize=${ALA_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -O1)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-gline-tables-only)
  else()
    add_compile_options(-g1)
  endif()
  add_link_options(-fsanitize=${ALA_SANITIZE})
endif()

if(ALA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ALA_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
