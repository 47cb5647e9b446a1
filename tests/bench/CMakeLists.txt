# Benchmarks: programs that print figures. Never assert times (a shared machine makes them
# noise); ctest only smoke-runs them at a small size, labelled "bench", so they keep building
# and running.
add_executable(bench_structured_mesh bench_structured_mesh.cpp)
target_link_libraries(bench_structured_mesh PRIVATE shellforge_core shellforge_warnings)
add_test(NAME bench_structured_mesh_smoke COMMAND bench_structured_mesh 100 50)
set_tests_properties(bench_structured_mesh_smoke PROPERTIES LABELS bench TIMEOUT 60)

# bench_drag_latency: a scripted handle drag through the real main window (needs a display:
# run it under xvfb-run by hand for the figures; the smoke test drags a few steps).
if(SHELLFORGE_BUILD_GUI)
  add_executable(bench_drag_latency bench_drag_latency.cpp)
  target_link_libraries(bench_drag_latency PRIVATE shellforge_ui Qt6::Test shellforge_warnings)
  add_test(NAME bench_drag_latency_smoke
    COMMAND xvfb-run -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:bench_drag_latency> --steps 6)
  set_tests_properties(bench_drag_latency_smoke PROPERTIES LABELS bench TIMEOUT 120 RESOURCE_LOCK xvfb
    ENVIRONMENT "QT_QPA_PLATFORM=xcb;LSAN_OPTIONS=detect_leaks=0;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config")
endif()

# bench_intersect: intersectSurfaces on the T joint of two cylinders at 10k, 100k, 1M, 4M faces
# (stages, R-tree builds, end to end, memory, band quality). With CGAL found (optional, never a
# dependency of the product) it also times PMP::corefine on the same tessellations.
add_executable(bench_intersect bench_intersect.cpp)
target_link_libraries(bench_intersect PRIVATE shellforge_core shellforge_warnings)
find_package(CGAL QUIET)
if(CGAL_FOUND)
  target_link_libraries(bench_intersect PRIVATE CGAL::CGAL)
  target_compile_definitions(bench_intersect PRIVATE SHELLFORGE_BENCH_WITH_CGAL)
endif()
add_test(NAME bench_intersect_smoke COMMAND bench_intersect --sizes 10000)
set_tests_properties(bench_intersect_smoke PROPERTIES LABELS bench TIMEOUT 120)

# bench_extrude: a 64-point ring swept into ~50 rings on a ~100k-face deck, optimization
# included (stages, faces, quality). Target: under 100 ms.
add_executable(bench_extrude bench_extrude.cpp)
target_link_libraries(bench_extrude PRIVATE shellforge_core shellforge_warnings)
add_test(NAME bench_extrude_smoke COMMAND bench_extrude --faces 10000 --runs 1)
set_tests_properties(bench_extrude_smoke PROPERTIES LABELS bench TIMEOUT 60)

# bench_facet_repair: repairFacets on an STL-like sphere (every triangle its own 3 points) at 100k
# and 1M triangles: the steps' times and peak memory. Target: about 1 s for 1M on one core.
add_executable(bench_facet_repair bench_facet_repair.cpp)
target_link_libraries(bench_facet_repair PRIVATE shellforge_mesh shellforge_warnings)
add_test(NAME bench_facet_repair_smoke COMMAND bench_facet_repair --sizes 10000 --runs 1)
set_tests_properties(bench_facet_repair_smoke PROPERTIES LABELS bench TIMEOUT 60)

# bench_boolean: union of two overlapping UV spheres at 10k, 100k, 1M faces (stages, end to end,
# faces/s, bytes per face). With CGAL found (optional, never a dependency of the product) it also
# times PMP::corefine_and_compute_union on the same meshes and compares the volumes.
add_executable(bench_boolean bench_boolean.cpp)
target_link_libraries(bench_boolean PRIVATE shellforge_core shellforge_warnings)
if(CGAL_FOUND)
  target_link_libraries(bench_boolean PRIVATE CGAL::CGAL)
  target_compile_definitions(bench_boolean PRIVATE SHELLFORGE_BENCH_WITH_CGAL)
endif()
add_test(NAME bench_boolean_smoke COMMAND bench_boolean --sizes 10000)
set_tests_properties(bench_boolean_smoke PROPERTIES LABELS bench TIMEOUT 120)

# bench_mesher: the frontal mesher end to end on a plate with four holes and a trimmed NURBS
# patch at 10k, 100k, 1M elements (elements/s, count against the estimate, quality). With gmsh on
# PATH (optional, never a dependency of the product) it meshes the plate with gmsh -2 too.
add_executable(bench_mesher bench_mesher.cpp)
target_link_libraries(bench_mesher PRIVATE shellforge_core shellforge_warnings)
add_test(NAME bench_mesher_smoke COMMAND bench_mesher --sizes 2000 --no-gmsh)
set_tests_properties(bench_mesher_smoke PROPERTIES LABELS bench TIMEOUT 60)

# bench_intersect_property: the intersection property test's generator over thousands of random
# pairs of every surface kind (success rate per kind pair and refusal family, slowest pairs).
add_executable(bench_intersect_property bench_intersect_property.cpp)
target_link_libraries(bench_intersect_property PRIVATE shellforge_core shellforge_warnings)
add_test(NAME bench_intersect_property_smoke COMMAND bench_intersect_property --pairs 28)
set_tests_properties(bench_intersect_property_smoke PROPERTIES LABELS bench TIMEOUT 120)

# bench_boolean_drag: a Boolean operand dragged through the EditableDocument, each step timed
# without and with the evaluation cache (faceted repairs kept, LiveBoolean), at 10k and 100k faces.
add_executable(bench_boolean_drag bench_boolean_drag.cpp)
target_link_libraries(bench_boolean_drag PRIVATE shellforge_core shellforge_warnings)
add_test(NAME bench_boolean_drag_smoke COMMAND bench_boolean_drag --sizes 10000 --steps 3)
set_tests_properties(bench_boolean_drag_smoke PROPERTIES LABELS bench TIMEOUT 120)
