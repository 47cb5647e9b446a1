shellforge_core_test(test_geometry shellforge_geometry test_curves.cpp test_surfaces.cpp test_chart.cpp
  test_lines.cpp test_stroke.cpp test_predicates.cpp)
shellforge_core_test(test_io shellforge_io test_mesh_io.cpp)
shellforge_core_test(test_mesh shellforge_mesh test_shell_mesh.cpp test_structured_mesh.cpp test_face_index.cpp test_quality.cpp
  test_constrained_triangulation.cpp test_facet_shell.cpp)
shellforge_core_test(test_model shellforge_core test_model_reader.cpp test_document.cpp
  test_editable_document.cpp test_ray_cast.cpp test_fe_assembly.cpp test_faceted_model.cpp
  test_size_field_handles.cpp test_mesh_centre.cpp)
# The GUI creation tools (issue 12).
shellforge_core_test(test_creation shellforge_core test_creation.cpp)
shellforge_core_test(test_primitive_placement shellforge_core test_primitive_placement.cpp)
# Copies, mirrors, arrays, delete with dependents (issue 12).
shellforge_core_test(test_model_patterns shellforge_core test_model_patterns.cpp)
shellforge_core_test(test_message_place shellforge_core test_message_place.cpp)
shellforge_core_test(test_ops shellforge_ops test_surface_newton.cpp test_intersection_curves.cpp test_trim_remesh.cpp)
# Sketch-and-extrude (issue 5), one program per part.
shellforge_core_test(test_imprint shellforge_ops test_imprint.cpp)
shellforge_core_test(test_mesh_optimize shellforge_ops test_mesh_optimize.cpp)
shellforge_core_test(test_extrude shellforge_core test_extrude.cpp test_extrude_hand.cpp)
# Sesam FEM export (issue 13), read back by a strict reader of the record layout.
shellforge_core_test(test_sesam shellforge_io test_sesam.cpp sesam_reader.cpp)
# Solver decks (issue 13); runs CalculiX and meshio, which scripts/setup installs.
shellforge_core_test(test_fe_writers shellforge_io test_fe_writers.cpp)
# The examples' decks run by CalculiX and compared with analytic solutions (issue 13).
shellforge_core_test(test_solver_runs shellforge_core test_solver_runs.cpp)
shellforge_core_test(test_analysis shellforge_core test_analysis.cpp)
shellforge_core_test(test_facet_readers shellforge_io test_facet_readers.cpp)
shellforge_core_test(test_facet_repair shellforge_mesh test_facet_repair.cpp test_triangle_intersection.cpp)
shellforge_core_test(test_mesh_boolean shellforge_ops test_mesh_boolean.cpp)
shellforge_core_test(test_live_boolean shellforge_ops test_live_boolean.cpp)
shellforge_core_test(test_max_min_polygon_triangulation shellforge_ops test_max_min_polygon_triangulation.cpp)
shellforge_core_test(test_small_patch_mesher shellforge_ops test_small_patch_mesher.cpp)
# Dragging a Boolean operand through the EditableDocument (issue 14 item 6).
shellforge_core_test(test_boolean_drag shellforge_core test_boolean_drag.cpp)
shellforge_core_test(test_frontal_surface shellforge_mesh test_frontal_surface.cpp)
# The frontal mesher in models (issue 11): examples, conformity, remesh, GUI-side evaluation.
shellforge_core_test(test_frontal_model shellforge_core test_frontal_model.cpp)
# The frontal mesher's size field and the metric algebra under it.
shellforge_core_test(test_size_field shellforge_mesh test_size_field.cpp)
shellforge_core_test(test_frontal_mesher shellforge_mesh test_frontal_mesher.cpp)
# The quality view's metric edge-length colouring of frontal surfaces.
shellforge_core_test(test_metric_edge_deviation shellforge_mesh test_metric_edge_deviation.cpp)
shellforge_core_test(test_intersect_property shellforge_core test_intersect_property.cpp)
shellforge_core_test(test_intersect_refine shellforge_core test_intersect_refine.cpp)
shellforge_core_test(test_intersect_mixed shellforge_core test_intersect_mixed.cpp)
# Real meshes (issue 14): data files of Debian's libcgal-demo, which scripts/setup installs; the
# few the test reads are extracted from its archive here, once.
set(SHELLFORGE_CGAL_DATA_ARCHIVE /usr/share/doc/libcgal-dev/data.tar.gz)
set(SHELLFORGE_REAL_MESHES_DIR ${CMAKE_BINARY_DIR}/test_data/cgal)
set(SHELLFORGE_REAL_MESHES eight.off blobby.off blobby_3cc.off cube-ouvert.off elephant-with-holes.off)
set(real_meshes_present TRUE)
foreach(name IN LISTS SHELLFORGE_REAL_MESHES)
  if(NOT EXISTS ${SHELLFORGE_REAL_MESHES_DIR}/data/meshes/${name})
    set(real_meshes_present FALSE)
  endif()
endforeach()
if(NOT real_meshes_present AND EXISTS ${SHELLFORGE_CGAL_DATA_ARCHIVE})
  list(TRANSFORM SHELLFORGE_REAL_MESHES PREPEND data/meshes/ OUTPUT_VARIABLE real_mesh_paths)
  file(ARCHIVE_EXTRACT INPUT ${SHELLFORGE_CGAL_DATA_ARCHIVE} DESTINATION ${SHELLFORGE_REAL_MESHES_DIR}
       PATTERNS ${real_mesh_paths})
endif()
shellforge_core_test(test_real_meshes shellforge_core test_real_meshes.cpp)
target_compile_definitions(test_real_meshes PRIVATE SHELLFORGE_REAL_MESHES_DIR="${SHELLFORGE_REAL_MESHES_DIR}")
