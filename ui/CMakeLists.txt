# shellforge_ui: Qt Widgets main window, viewport, panels and undo. No geometry algorithms here:
# the document (core) edits and evaluates, render draws and picks.
set(CMAKE_AUTOMOC ON)
find_package(Qt6 REQUIRED COMPONENTS Widgets OpenGL OpenGLWidgets Charts)
add_library(shellforge_ui STATIC
  analysis_panel.cpp analysis_panel.h
  analysis_text.cpp analysis_text.h
  attributes_dialog.cpp attributes_dialog.h
  boolean_dialog.cpp boolean_dialog.h
  dialog_runner.h
  export_dialog.cpp export_dialog.h
  facet_preview.cpp facet_preview.h
  document_session.cpp document_session.h
  load_dialog.cpp load_dialog.h
  creation_panel.cpp creation_panel.h creation_placement.cpp
  number_boxes.cpp number_boxes.h
  primitive_dialog.cpp primitive_dialog.h
  pattern_dialog.cpp pattern_dialog.h
  main_window.cpp main_window.h
  materials_panel.cpp materials_panel.h
  messages_panel.cpp messages_panel.h
  model_tree.cpp model_tree.h
  properties_panel.cpp properties_panel.h
  quality_panel.cpp quality_panel.h
  selection.h
  size_field_rows.cpp size_field_rows.h
  support_dialog.cpp support_dialog.h
  viewport_widget.cpp viewport_widget.h)
target_include_directories(shellforge_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(shellforge_ui PUBLIC cxx_std_20)
# PUBLIC so the shellforge executable reports the same version as project() declares.
target_compile_definitions(shellforge_ui PUBLIC SHELLFORGE_VERSION="${PROJECT_VERSION}")
target_link_libraries(shellforge_ui
  PUBLIC shellforge_render shellforge_core Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets
  PRIVATE Qt6::Charts shellforge_warnings)
