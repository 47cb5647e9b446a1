include(GoogleTest)

# shellforge_core_test(NAME LIBRARY sources... [LABELS more...]): a GoogleTest executable for
# one part of core, linked against that part only and labelled "core", so `ctest -L core` runs
# everything that needs no display (and the extra labels, e.g. "solver" for tests running one).
function(shellforge_core_test name library)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "LABELS")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest GTest::gtest_main shellforge_warnings)
  target_compile_definitions(${name} PRIVATE
    SHELLFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SHELLFORGE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${name} PROPERTIES LABELS "core;${arg_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(cli)
add_subdirectory(bench)
if(SHELLFORGE_BUILD_GUI)
  add_subdirectory(ui)
  add_subdirectory(render)
endif()

# The README's first command, headless: it must build nothing new and print the summary of the
# platform example (this caught scripts/run passing an option the CLI does not know).
add_test(NAME scripts.run_headless COMMAND ${PROJECT_SOURCE_DIR}/scripts/run --headless)
set_tests_properties(scripts.run_headless PROPERTIES LABELS cli TIMEOUT 300
  PASS_REGULAR_EXPRESSION "model platform: 15 surfaces.*wrote out/report.json")
