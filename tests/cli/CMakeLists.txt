# Tests of the real shellforge-cli executable (label "cli": `ctest -L cli`).
#
#   cli.bad.*       bad model files (tests/cli/bad/): exit status exactly 1, never a signal, and
#                   a message `error: FILE: JSON.PATH: what` naming the file and the field;
#                   `run` also leaves a report.json with "ok": false.
#   cli.check.*     the same through `shellforge-cli check` where checking alone must catch it.
#   cli.usage.*     usage errors: exit status exactly 2.
#   cli.run.*, cli.quality.*, cli.help, cli.version: good paths.
#   cli.example.*   every resources/examples/NAME.json replayed, its report compared with
#                   NAME.expected.json by report_compare (floats within tolerance, time_s
#                   ignored). Regenerate the expected reports with tests/cli/update_expected.sh.
#   cli.report_compare.*, cli.selftest.*: the comparator and the replay machinery themselves.
#
# Each case is one `cmake -P` script run: run_cli.cmake (one CLI run, documented at its top),
# run_example.cmake or quality_roundtrip.cmake.

add_executable(report_compare report_compare.cpp)
target_link_libraries(report_compare PRIVATE nlohmann_json::nlohmann_json shellforge_warnings)

set(CLI_SOURCE "${CMAKE_CURRENT_SOURCE_DIR}")
set(CLI_OUT "${CMAKE_CURRENT_BINARY_DIR}/out")
set(CLI_BAD "${CLI_SOURCE}/bad")
set(CLI_MODELS "${CLI_SOURCE}/models")

# shellforge_cli_test(NAME RC code ARGS args...
#                     [STDERR regex] [STDOUT regex] [REJECT_STDOUT regex] [WORKDIR dir] [CLEAN dir]
#                     [SETUP args...] [DIR dir DIR_FILES files...] [FILE file FILE_REGEX regex]
#                     [PROGRAM target] [TIMEOUT seconds])
# One run of the CLI (or PROGRAM) through run_cli.cmake; the keywords map to its -D variables.
function(shellforge_cli_test name)
  cmake_parse_arguments(T "" "RC;STDERR;STDOUT;REJECT_STDOUT;WORKDIR;CLEAN;DIR;FILE;FILE_REGEX;PROGRAM;TIMEOUT"
                        "ARGS;SETUP;DIR_FILES" ${ARGN})
  if(NOT DEFINED T_PROGRAM)
    set(T_PROGRAM shellforge-cli)
  endif()
  if(NOT DEFINED T_TIMEOUT)
    set(T_TIMEOUT 60)
  endif()
  # Lists travel through add_test with their semicolons escaped.
  list(JOIN T_ARGS "\\;" args)
  list(JOIN T_SETUP "\\;" setup)
  list(JOIN T_DIR_FILES "\\;" dir_files)
  set(defs "-DCLI=$<TARGET_FILE:${T_PROGRAM}>" "-DEXPECT_RC=${T_RC}" "-DARGS=${args}" "-DTIMEOUT=${T_TIMEOUT}")
  foreach(pair STDERR:EXPECT_STDERR STDOUT:EXPECT_STDOUT REJECT_STDOUT:REJECT_STDOUT WORKDIR:WORKING_DIRECTORY
               CLEAN:CLEAN_DIR DIR:EXPECT_DIR FILE:EXPECT_FILE FILE_REGEX:EXPECT_FILE_REGEX)
    string(REPLACE ":" ";" pair "${pair}")
    list(GET pair 0 key)
    list(GET pair 1 variable)
    if(DEFINED T_${key})
      list(APPEND defs "-D${variable}=${T_${key}}")
    endif()
  endforeach()
  if(T_SETUP)
    list(APPEND defs "-DSETUP_ARGS=${setup}")
  endif()
  if(DEFINED T_DIR)
    list(APPEND defs "-DEXPECT_DIR_FILES=${dir_files}")
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${defs} -P "${CLI_SOURCE}/run_cli.cmake")
  set_tests_properties(${name} PROPERTIES LABELS cli TIMEOUT ${T_TIMEOUT})
endfunction()

# bad_model(CASE REGEX [CHECK] [FILE name.json] [ARGS extra...])
# cli.bad.CASE: `shellforge-cli run CASE.json --out OUT --quiet`, run in tests/cli/bad so the
# message names the file as given; exit 1, stderr `^error: CASE.json: REGEX`, and OUT/report.json
# says "ok": false. With CHECK, also cli.check.CASE: `shellforge-cli check CASE.json` fails alike.
function(bad_model case regex)
  cmake_parse_arguments(B "CHECK" "FILE" "ARGS" ${ARGN})
  if(NOT B_FILE)
    set(B_FILE "${case}.json")
  endif()
  string(REPLACE "." "\\." file_regex "${B_FILE}")
  set(out "${CLI_OUT}/bad/${case}")
  shellforge_cli_test(cli.bad.${case} RC 1 WORKDIR "${CLI_BAD}" CLEAN "${out}"
    ARGS run ${B_FILE} --out "${out}" --quiet ${B_ARGS}
    STDERR "^error: ${file_regex}: ${regex}"
    FILE "${out}/report.json" FILE_REGEX "\"ok\": false")
  if(B_CHECK)
    shellforge_cli_test(cli.check.${case} RC 1 WORKDIR "${CLI_BAD}"
      ARGS check ${B_FILE} ${B_ARGS}
      STDERR "^error: ${file_regex}: ${regex}")
  endif()
endfunction()

# --- bad inputs ------------------------------------------------------------------------------
bad_model(missing_file [[cannot open model file: No such file or directory]] CHECK FILE missing.json)
bad_model(not_json [[not valid JSON: parse error at line 4, column 52: ]] CHECK)
bad_model(unknown_top_key [[exprot: unknown key \(expected one of: shellforge, name, ]] CHECK)
bad_model(unknown_curve_key [[curves\.c1\.colour: unknown key \(expected one of: ]] CHECK)
bad_model(unknown_curve_type [[curves\.c1\.type: unknown curve type "helix"]] CHECK)
bad_model(unknown_surface_type [[surfaces\.blob\.type: unknown surface type "ellipsoid"]] CHECK)
bad_model(missing_radius [[surfaces\.main: missing required key "radius"]] CHECK)
bad_model(wrong_type [[surfaces\.main\.radius: expected a number, got a string]] CHECK)
bad_model(nan [[not valid JSON: parse error at line 4, column 80: .*'"radius": N']] CHECK)
bad_model(infinity [[not valid JSON: parse error at line 4, column 80: .*'"radius": I']] CHECK)
bad_model(huge_number [[not valid JSON: number 1e400 at line 4, column 80 is out of range \(numbers must be finite\)]] CHECK)
bad_model(huge_negative_point [[not valid JSON: number -1e400 at line 4, column 47 is out of range \(numbers must be finite\)]] CHECK)
bad_model(huge_segments [[not valid JSON: number 1e400 at line 4, column 112 is out of range \(numbers must be finite\)]] CHECK)
bad_model(zero_radius [[surfaces\.ball\.radius: must be > 0, got 0]] CHECK)
bad_model(negative_radius [[surfaces\.main\.radius: must be > 0, got -1]] CHECK)
bad_model(zero_segments [[surfaces\.main\.segments\[0\]: must be >= 1, got 0]] CHECK)
bad_model(negative_segments [[curves\.c1\.segments: must be >= 1, got -3]] CHECK)
bad_model(fractional_segments [[surfaces\.main\.segments\[1\]: expected an integer, got 2\.5]] CHECK)
bad_model(schema_version [[shellforge: schema version 2 is not supported \(this build reads version 1\)]] CHECK)
bad_model(undefined_curve [[surfaces\.deck\.boundary\[2\]: curve "topp" is not defined]] CHECK)
bad_model(undefined_surface_op [[operations\[0\]\.surface: surface "plat" is not defined]] CHECK)
bad_model(undefined_surface_export [[export\[0\]\.surfaces\[1\]: surface "deck" is not defined]] CHECK)
bad_model(unknown_extension [[export\[0\]\.path: unknown extension "\.step" \(expected \.obj, \.stl, \.vtk, \.msh, \.inp, \.bdf or \.fem\)]] CHECK)
# Found while evaluating (run only: check validates the file, it does not build the geometry).
bad_model(arc_off_radius [[curves\.a1: end point is at distance 2 from center but start is at 1 ]])
bad_model(coons_gap [[surfaces\.deck: curves "bottom" and "right" do not meet: gap 0\.5]])
bad_model(coons_segment_mismatch
  [[surfaces\.deck\.boundary: opposite curves "bottom" \(8 segments\) and "top" \(6 segments\) must have equal segment counts]])
# 2e9 segments on the curve opposite a 4-segment one: refused before it is discretized.
bad_model(coons_huge_mismatch
  [[surfaces\.deck\.boundary: opposite curves "bottom" \(4 segments\) and "top" \(2000000000 segments\) must have equal]])
set_tests_properties(cli.bad.coons_huge_mismatch PROPERTIES TIMEOUT 10)
bad_model(tangent [[operations\[0\]: surfaces "tube" and "wall" are tangent near \(1, 0, 0\) \(parallel normals\) with no transversal intersection]])
bad_model(intersect [[operations\[0\]: surfaces "a" and "b" coincide \(overlap over an area, parallel normals\) near \(0\.5, 0\.5, 0\): they cannot be intersected]])
# Extrusion (sketch and extrude): refused with the mesh unchanged, the message naming the operation.
bad_model(extrude_camera_length
  [[operations\[0\]\.profile\.camera\.view: expected 16 numbers \(a column-major 4x4 matrix\), got an array of 15]] CHECK)
bad_model(extrude_open_ring [[operations\[0\]: extrude on surface "deck": base ring is open: the base stroke ends at ]])
bad_model(extrude_off_surface
  [[operations\[0\]: extrude on surface "deck": base stroke is off the surface: its point \(0\.8, 0, 0\.6\) is 0\.6 from the mesh .*; draw the base ring on the surface]])
# Found by fuzz_model: a base point far off the surface made the stroke's resampling ask for
# millions of ring nodes (a 12 s timeout) before the off-surface check ran.
bad_model(extrude_base_far_off
  [[operations\[0\]: extrude on surface "deck": base stroke is off the surface: its point \(-772741, -0\.207055, 0\) is .* from the mesh]])
# Found by fuzz_model (a 10 s timeout under ASan and UBSan; 0.25 s in a release build): a tube of
# 3 faces round, 81 along, its facets 0.3 of the radius off the cylinder. Each plate edge near
# it has dozens of thin facets to solve against (60k edge-surface solves), and the band cannot
# be grown clear of the rim in the chart. Refining near the place and trying again (as a fold
# is) did not converge within the rounds' bound (1.6 s), so the refusal stands, with the place.
bad_model(tube_of_three_faces_round
  [[operations\[0\]: surface "tube" \(intersected with "plate"\): the trimming curve still crosses the rim of its band in the chart after growing it 16 times near .*: use more segments on surface "tube" there]])
bad_model(extrude_folding_profile [[operations\[0\]: extrude on surface "deck": profile folds back: it crosses itself near ]])
bad_model(extrude_singular_camera [[operations\[0\]: extrude on surface "deck": camera: the projection matrix is singular]])
bad_model(extrude_then_intersect
  [[operations\[1\]: surface "deck" was extruded by operations\[0\]: its mesh is no longer on its surface and cannot be intersected]])
# Frontal meshes and trimmed surfaces (issue 11).
bad_model(frontal_segments [[surfaces\.deck\.segments: a frontal mesh takes its element sizes from mesh\.size, not segments]] CHECK)
bad_model(trim_structured
  [[surfaces\.deck\.trim: a trimmed surface is meshed by the frontal mesher: add "mesh": {"type": "frontal", "size": \.\.\.}]] CHECK)
bad_model(trim_off_surface [[curves\.hole: curve "hole" is off a surface that uses it: its point \(1\.4, 1, 0\.5\) is 0\.5 from it]])
bad_model(trim_crossing_holes [[surfaces\.deck: "west" and "east" cross or touch at \(]])
# A size of 1e-5 on a 2 x 2 deck: about 5e10 nodes, refused from an estimate before the boundary is triangulated.
bad_model(frontal_too_fine [[surfaces\.deck: the size field asks for about 4\.62e\+10 nodes on this surface, more than the limit of 50000000]])
set_tests_properties(cli.bad.frontal_too_fine PROPERTIES TIMEOUT 60)
# 100000 x 100000 segments: 2e10 faces, refused before anything is allocated (hence the timeout).
bad_model(too_many_faces
  [[surfaces: the structured meshes would have 2e\+10 faces, more than the limit of 5e\+07 \(--max-faces\)]] CHECK)
set_tests_properties(cli.bad.too_many_faces cli.check.too_many_faces PROPERTIES TIMEOUT 10)
# A small valid model (1056 faces) over a --max-faces of 1000.
bad_model(max_faces_option [[surfaces: the structured meshes would have 1056 faces, more than the limit of 1000 ]]
  CHECK FILE ../models/small.json ARGS --max-faces 1000)
shellforge_cli_test(cli.run.max_faces_at_limit RC 0 WORKDIR "${CLI_MODELS}" CLEAN "${CLI_OUT}/max_faces_at_limit"
  ARGS run small.json --out "${CLI_OUT}/max_faces_at_limit" --quiet --max-faces 1056)

# An export into a missing folder: exit 1 and no export written at all, not even the ones listed
# before it; the out folder holds the failure report only.
bad_model(export_missing_folder [[export\[2\]\.path: folder .*no_such_folder does not exist]])
shellforge_cli_test(cli.bad.export_missing_folder.nothing_written RC 1 WORKDIR "${CLI_BAD}"
  CLEAN "${CLI_OUT}/export_missing_folder_files"
  ARGS run export_missing_folder.json --out "${CLI_OUT}/export_missing_folder_files" --quiet
  STDERR [[^error: export_missing_folder\.json: export\[2\]\.path: folder ]]
  DIR "${CLI_OUT}/export_missing_folder_files" DIR_FILES report.json)
# Same with --report elsewhere: the out folder stays completely empty.
shellforge_cli_test(cli.bad.export_missing_folder.out_stays_empty RC 1 WORKDIR "${CLI_BAD}"
  CLEAN "${CLI_OUT}/export_missing_folder_empty"
  ARGS run export_missing_folder.json --out "${CLI_OUT}/export_missing_folder_empty/out" --quiet
       --report "${CLI_OUT}/export_missing_folder_empty/report.json"
  STDERR [[^error: export_missing_folder\.json: export\[2\]\.path: folder ]]
  DIR "${CLI_OUT}/export_missing_folder_empty/out" DIR_FILES
  FILE "${CLI_OUT}/export_missing_folder_empty/report.json" FILE_REGEX "\"ok\": false")
# A failing run replaces the report of an earlier good run in the same folder.
shellforge_cli_test(cli.bad.replaces_stale_report RC 1 WORKDIR "${CLI_BAD}" CLEAN "${CLI_OUT}/stale_report"
  SETUP run ../models/small.json --out "${CLI_OUT}/stale_report" --quiet
  ARGS run wrong_type.json --out "${CLI_OUT}/stale_report" --quiet
  STDERR [[^error: wrong_type\.json: surfaces\.main\.radius: ]]
  FILE "${CLI_OUT}/stale_report/report.json" FILE_REGEX "\"ok\": false")

# --- usage and good paths ----------------------------------------------------------------------
shellforge_cli_test(cli.help RC 0 ARGS --help STDOUT "^usage:\n  shellforge-cli run MODEL\\.json .*exit status: 0 success, 1 bad input")
shellforge_cli_test(cli.help_short RC 0 ARGS check x.json -h STDOUT "^usage:\n")
shellforge_cli_test(cli.version RC 0 ARGS --version STDOUT "^shellforge-cli 0\\.1\\.0\n$")
shellforge_cli_test(cli.usage.no_arguments RC 2 STDERR "^shellforge-cli: no command given\nusage:")
shellforge_cli_test(cli.usage.unknown_option RC 2 WORKDIR "${CLI_MODELS}" ARGS run small.json --frobnicate
  STDERR "^shellforge-cli: unknown option --frobnicate\nusage:")
shellforge_cli_test(cli.usage.unknown_command RC 2 WORKDIR "${CLI_MODELS}" ARGS mesh small.json
  STDERR "^shellforge-cli: unknown command \"mesh\"")
shellforge_cli_test(cli.usage.no_model RC 2 ARGS run STDERR "^shellforge-cli: run needs a file")
shellforge_cli_test(cli.usage.extra_argument RC 2 WORKDIR "${CLI_MODELS}" ARGS check small.json other.json
  STDERR "^shellforge-cli: unexpected argument \"other\\.json\"")
shellforge_cli_test(cli.usage.option_without_value RC 2 WORKDIR "${CLI_MODELS}" ARGS run small.json --out
  STDERR "^shellforge-cli: --out needs a value")
shellforge_cli_test(cli.usage.bad_max_faces RC 2 WORKDIR "${CLI_MODELS}" ARGS check small.json --max-faces lots
  STDERR "^shellforge-cli: --max-faces expects a positive number, got \"lots\"")

# check validates and writes nothing (run in an empty folder that must stay empty).
shellforge_cli_test(cli.check.good RC 0 WORKDIR "${CLI_OUT}/check_good" CLEAN "${CLI_OUT}/check_good"
  ARGS check "${CLI_MODELS}/small.json"
  STDOUT "small\\.json: ok \\(0 curves, 2 surfaces, 0 operations, 5 exports\\)"
  DIR "${CLI_OUT}/check_good" DIR_FILES)
shellforge_cli_test(cli.run.good RC 0 WORKDIR "${CLI_MODELS}" CLEAN "${CLI_OUT}/run_good"
  ARGS run small.json --out "${CLI_OUT}/run_good"
  STDOUT "^model small: 2 surfaces, 1056 faces, 569 vertices\n.*wrote [^\n]*report\\.json\n$"
  DIR "${CLI_OUT}/run_good" DIR_FILES report.json small.obj small.stl small_ascii.stl small.msh tube.msh
  FILE "${CLI_OUT}/run_good/report.json" FILE_REGEX "\"ok\": true")
shellforge_cli_test(cli.run.quiet RC 0 WORKDIR "${CLI_MODELS}" CLEAN "${CLI_OUT}/run_quiet"
  ARGS run small.json --out "${CLI_OUT}/run_quiet" --quiet STDOUT "^$")
shellforge_cli_test(cli.run.report_option RC 0 WORKDIR "${CLI_MODELS}" CLEAN "${CLI_OUT}/run_report"
  ARGS run small.json --out "${CLI_OUT}/run_report/meshes" --report "${CLI_OUT}/run_report/small.report.json" --quiet
  DIR "${CLI_OUT}/run_report" DIR_FILES small.report.json meshes/small.obj meshes/small.stl meshes/small_ascii.stl
      meshes/small.msh meshes/tube.msh)

# quality on what run wrote: the triangle count equals the report's faces.
add_test(NAME cli.quality.roundtrip COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:shellforge-cli>
  "-DMODEL=${CLI_MODELS}/small.json" "-DOUT=${CLI_OUT}/quality_roundtrip" -P "${CLI_SOURCE}/quality_roundtrip.cmake")
set_tests_properties(cli.quality.roundtrip PROPERTIES LABELS cli TIMEOUT 120)
shellforge_cli_test(cli.quality.broken_obj RC 1 WORKDIR "${CLI_MODELS}" ARGS quality broken.obj
  STDERR [[^error: broken\.obj:5: expected a vertex index in a face, found "x"]])
shellforge_cli_test(cli.quality.broken_msh RC 1 WORKDIR "${CLI_MODELS}" ARGS quality broken.msh
  STDERR [[^error: broken\.msh:11: expected the x coordinate of a node]])
shellforge_cli_test(cli.quality.missing_file RC 1 WORKDIR "${CLI_MODELS}" ARGS quality nothere.obj
  STDERR [[^error: cannot open nothere\.obj: No such file or directory]])
shellforge_cli_test(cli.quality.unknown_extension RC 1 WORKDIR "${CLI_MODELS}" ARGS quality small.json
  STDERR [[^error: cannot read small\.json: unknown mesh format extension "\.json"]])

# --- report_compare and example replays ------------------------------------------------------------
# replay_example(TEST_NAME MODEL OUT): run MODEL, compare its report with MODEL's .expected.json.
function(replay_example test model out)
  string(REGEX REPLACE "\\.json$" ".expected.json" expected "${model}")
  add_test(NAME ${test} COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:shellforge-cli>
    -DCOMPARE=$<TARGET_FILE:report_compare> "-DMODEL=${model}" "-DEXPECTED=${expected}" "-DOUT=${out}"
    -P "${CLI_SOURCE}/run_example.cmake")
  set_tests_properties(${test} PROPERTIES LABELS cli TIMEOUT 300)
endfunction()

file(GLOB examples CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/resources/examples/*.json")
list(FILTER examples EXCLUDE REGEX "\\.expected\\.json$")
foreach(model IN LISTS examples)
  get_filename_component(name "${model}" NAME_WE)
  # An example without NAME.expected.json still gets its test, which fails saying so.
  replay_example(cli.example.${name} "${model}" "${CMAKE_BINARY_DIR}/examples/${name}")
endforeach()

# The replay machinery on a model of its own (tests/cli/selftest), and the comparator's verdicts.
replay_example(cli.selftest.replay "${CLI_SOURCE}/selftest/tiny.json" "${CLI_OUT}/selftest")
shellforge_cli_test(cli.report_compare.same RC 0 PROGRAM report_compare
  ARGS "${CLI_SOURCE}/selftest/tiny.expected.json" "${CLI_SOURCE}/selftest/tiny.within_tolerance.json" STDOUT "^$")
shellforge_cli_test(cli.report_compare.differs RC 1 PROGRAM report_compare STDERR "^$"
  ARGS "${CLI_SOURCE}/selftest/tiny.expected.json" "${CLI_SOURCE}/selftest/tiny.different.json"
  STDOUT [[^model: expected "tiny", got "tinny"
ok: expected true, got false
surfaces\.lid\.vertices: expected 25, got 26
surfaces\.lid\.area: expected [0-9.]+, got 4\.000[0-9]* \(difference [^)]*\)
surfaces\.lid\.regions\[0\]\.attributes\.material: missing \(expected "S355"\)
surfaces\.lid\.quality\.histogram: expected 10 elements, got 9
surfaces\.lid\.quality\.extra: unexpected key \(got 1\)
exports: expected an array \["tiny\.obj"\], got a string "tiny\.obj"
8 difference\(s\) between ]]
  REJECT_STDOUT "time_s|stddev|mean")
shellforge_cli_test(cli.report_compare.usage RC 2 PROGRAM report_compare ARGS only_one.json STDERR "^usage: report_compare")
shellforge_cli_test(cli.report_compare.unreadable RC 2 PROGRAM report_compare WORKDIR "${CLI_MODELS}"
  ARGS small.json nothere.json STDERR "^report_compare: cannot open nothere\\.json")
