# The engine, one static library per part so each builds and tests on its own:
#   geometry <- mesh <- model, geometry <- io <- model. shellforge_core is all of them.
# No Qt, no OpenGL, no GLM anywhere below.
function(shellforge_core_part name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_link_libraries(${name} PRIVATE shellforge_warnings)
endfunction()

shellforge_core_part(shellforge_geometry
  geometry/curve.cpp
  geometry/curves.cpp
  geometry/nurbs_curve.cpp
  geometry/nurbs_basis.cpp
  geometry/surface.cpp
  geometry/surfaces.cpp
  geometry/nurbs_surface.cpp
  geometry/coons.cpp
  geometry/lines.cpp
  geometry/stroke.cpp
  geometry/predicates.cpp
  geometry/triangle_intersection.cpp
  geometry/heap_reuse.cpp)
target_link_libraries(shellforge_geometry PUBLIC Eigen3::Eigen PRIVATE Boost::boost)

shellforge_core_part(shellforge_io
  io/atomic_file.cpp
  io/mesh_writers.cpp
  io/mesh_readers.cpp
  io/fe_writers.cpp
  io/sesam_writer.cpp
  io/inp_writer.cpp
  io/bdf_writer.cpp
  io/fe_nodal_loads.cpp
  io/facet_readers.cpp
  io/ply_reader.cpp
  io/vrml_reader.cpp
  io/dxf_reader.cpp)
target_link_libraries(shellforge_io PUBLIC Eigen3::Eigen)

# OpenMesh is public: ShellMesh (mesh/shell_mesh.h) is an OpenMesh TriMesh.
shellforge_core_part(shellforge_mesh
  mesh/shell_mesh.cpp
  mesh/structured_mesh.cpp
  mesh/face_index.cpp
  mesh/mesh_checkpoint.cpp mesh/local_refinement.cpp
  mesh/quality.cpp mesh/mesh_centre.cpp
  mesh/metric_edge_deviation.cpp
  mesh/metric.cpp
  mesh/frontal_remesh.cpp mesh/internal/region_cut.cpp
  mesh/size_field.cpp
  mesh/constrained_triangulation.cpp
  mesh/frontal_mesher.cpp mesh/internal/frontal_triangulation.cpp mesh/internal/frontal_enhancement.cpp mesh/internal/frontal_background.cpp
  mesh/facet_shell.cpp
  mesh/facet_repair.cpp
  mesh/internal/point_weld.cpp
  mesh/internal/polygon_split.cpp
  mesh/internal/facet_topology.cpp
  mesh/internal/self_intersections.cpp
  mesh/frontal_surface.cpp mesh/internal/frontal_surface_geometry.cpp)
target_link_libraries(shellforge_mesh PUBLIC shellforge_geometry OpenMeshCore PRIVATE Boost::boost)

# Operations on meshed surfaces: intersection and trimming (Coelho, Gattass and de Figueiredo),
# imprint, optimization and extrusion (sketch-based mesh extrusion).
shellforge_core_part(shellforge_ops
  ops/surface_newton.cpp
  ops/intersection_points.cpp
  ops/intersection_curve_builder.cpp
  ops/intersection_curves.cpp
  ops/trim_remesh.cpp
  ops/intersect.cpp
  ops/imprint.cpp
  ops/mesh_optimize.cpp
  ops/extrude.cpp
  ops/mesh_boolean.cpp
  ops/planar_patch_remesh.cpp
  ops/intersect_mixed.cpp
  ops/internal/boolean_pair.cpp
  ops/internal/boolean_imprint.cpp
  ops/internal/max_min_polygon_triangulation.cpp ops/internal/small_patch_mesher.cpp
  ops/live_boolean.cpp)
target_link_libraries(shellforge_ops PUBLIC shellforge_mesh PRIVATE Boost::boost)

shellforge_core_part(shellforge_model
  model/model.cpp
  model/model_reader.cpp
  model/model_writer.cpp
  model/surface_meshing_json.cpp
  model/analysis_spec.cpp
  model/analysis.cpp
  model/operations.cpp
  model/handles.cpp
  model/document.cpp model/evaluation_cache.cpp
  model/fe_assembly.cpp
  model/editable_document.cpp
  model/report.cpp
  model/ray_cast.cpp model/coons_loop.cpp model/work_plane.cpp model/curve_construction.cpp
  model/primitive_placement.cpp
  model/model_patterns.cpp
  model/message_place.cpp)
target_link_libraries(shellforge_model PUBLIC shellforge_ops shellforge_mesh shellforge_io PRIVATE nlohmann_json::nlohmann_json)

add_library(shellforge_core INTERFACE)
target_link_libraries(shellforge_core INTERFACE shellforge_model shellforge_ops shellforge_mesh shellforge_io shellforge_geometry)
