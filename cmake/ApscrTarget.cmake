# apscr_target(<target> [SANITIZERS_LINK_ONLY]): the one place that applies the project's
# language level, warnings and sanitizers to a target of ours (never to imported or generated
# code). SANITIZERS_LINK_ONLY: the target's own sources are compiled without the sanitizers
# and linked with their runtime; the libraries it calls stay instrumented, but inline and
# template code its sources share with them may be linked from its plain copy (the linker
# keeps the first). For the command line in the asan build only.
include_guard(GLOBAL)

option(APSCR_WERROR "Treat warnings as errors" OFF)
option(APSCR_FUZZ "Instrument our targets for libFuzzer (clang) and build tests/fuzz" OFF)
set(APSCR_SANITIZE "" CACHE STRING "Sanitizers to build with: empty, 'address;undefined' or 'thread'")
set(APSCR_NO_SANITIZE "" CACHE STRING "Checks of those sanitizers left out, e.g. 'alignment;null'")

function(apscr_target target)
  cmake_parse_arguments(ARG "SANITIZERS_LINK_ONLY" "" "" ${ARGN})
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast>
    $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<BOOL:${APSCR_WERROR}>>:-Werror>)
  if(APSCR_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  if(APSCR_SANITIZE)
    string(REPLACE ";" "," _san "${APSCR_SANITIZE}")
    if(NOT ARG_SANITIZERS_LINK_ONLY)
      target_compile_options(${target} PRIVATE -fsanitize=${_san} -fno-omit-frame-pointer
                             -fno-sanitize-recover=all)
      if(APSCR_NO_SANITIZE)
        string(REPLACE ";" "," _no "${APSCR_NO_SANITIZE}")
        target_compile_options(${target} PRIVATE -fno-sanitize=${_no})
      endif()
    endif()
    target_link_options(${target} PUBLIC -fsanitize=${_san})
  endif()
endfunction()

# apscr_test_optimization(<target>): with APSCR_TESTS_O0 (the asan preset), a test program's own
# sources at -O0: they compile in about half the time. The libraries they test keep the build's
# level, but inline and template code a test shares with them may be linked from its -O0 copy.
option(APSCR_TESTS_O0 "Compile the test programs' own sources at -O0" OFF)
function(apscr_test_optimization target)
  if(APSCR_TESTS_O0)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

# apscr_library(<name> SOURCES ... ): apscr_<name> with alias apscr::<name>, public include/ dir.
function(apscr_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_library(apscr_${name} ${ARG_SOURCES})
  add_library(apscr::${name} ALIAS apscr_${name})
  target_include_directories(apscr_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  apscr_target(apscr_${name})
endfunction()
