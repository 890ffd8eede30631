# libFuzzer targets (preset `fuzz`: clang, address + undefined sanitizers). Each ctest test
# runs one fuzzer for a bounded time from its seed corpus.
set(APSCR_FUZZ_SECONDS 15 CACHE STRING "How long each fuzz test runs")
foreach(name fuzz_map fuzz_camera fuzz_ir_detector)
  add_executable(${name} ${name}.cpp)
  apscr_target(${name})
  target_link_libraries(${name} PRIVATE apscr::localization)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
function(apscr_fuzz_test name corpus)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  file(MAKE_DIRECTORY ${work})
  add_test(NAME ${name} COMMAND ${name} -max_total_time=${APSCR_FUZZ_SECONDS} -timeout=10
           -rss_limit_mb=2048 ${work} ${corpus})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()
apscr_fuzz_test(fuzz_map ${CMAKE_CURRENT_SOURCE_DIR}/corpus/map)
apscr_fuzz_test(fuzz_camera ${CMAKE_CURRENT_SOURCE_DIR}/corpus/camera)
apscr_fuzz_test(fuzz_ir_detector ${CMAKE_CURRENT_SOURCE_DIR}/corpus/ir)
