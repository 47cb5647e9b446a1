# GUI tests. They need an X display with GLX: each runs under its own xvfb-run server with a
# 24-bit screen (xvfb-run's default 8-bit one offers no usable GL visual), and Mesa's llvmpipe
# supplies an OpenGL 4.5 core context there. QT_QPA_PLATFORM=xcb because Qt 6.4's "offscreen"
# platform crashes with QOpenGLWidget. The --version/--help/usage tests run with no display at
# all, to prove that argument handling never needs one.
set(CMAKE_AUTOMOC ON)

set(SHELLFORGE_XVFB xvfb-run -a -s "-screen 0 1280x1024x24")

add_executable(test_main_window test_main_window.cpp)
target_link_libraries(test_main_window PRIVATE shellforge_ui Qt6::Test shellforge_warnings)
target_compile_definitions(test_main_window PRIVATE
  SHELLFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHELLFORGE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
# The test runs the shellforge executable for --screenshot.
add_dependencies(test_main_window shellforge)

# The creation tools (issue 12): their own program, so that it builds and runs alone.
add_executable(test_creation_tools test_creation_tools.cpp)
target_link_libraries(test_creation_tools PRIVATE shellforge_ui Qt6::Test shellforge_warnings)
target_compile_definitions(test_creation_tools PRIVATE SHELLFORGE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_creation_tools shellforge-cli)
add_test(NAME ui.creation_tools COMMAND ${SHELLFORGE_XVFB} $<TARGET_FILE:test_creation_tools>)

# Copy, mirror, arrays and delete with dependents (issue 12).
add_executable(test_pattern_tools test_pattern_tools.cpp)
target_link_libraries(test_pattern_tools PRIVATE shellforge_ui Qt6::Test shellforge_warnings)
target_compile_definitions(test_pattern_tools PRIVATE SHELLFORGE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_pattern_tools shellforge-cli)
add_test(NAME ui.pattern_tools COMMAND ${SHELLFORGE_XVFB} $<TARGET_FILE:test_pattern_tools>)

add_test(NAME ui.main_window COMMAND ${SHELLFORGE_XVFB} $<TARGET_FILE:test_main_window>)

# Messages that frame their place, actionable refusals, the small window items (issue 12).
add_executable(test_messages test_messages.cpp)
target_link_libraries(test_messages PRIVATE shellforge_ui Qt6::Test shellforge_warnings)
target_compile_definitions(test_messages PRIVATE SHELLFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHELLFORGE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_messages shellforge-cli)
add_test(NAME ui.messages COMMAND ${SHELLFORGE_XVFB} $<TARGET_FILE:test_messages>)

# The GUI killed (SIGKILL) after an edit and restarted on the same settings folder: the
# recovery bar must restore the edit (the program runs itself as the process it kills).
add_executable(test_crash_recovery test_crash_recovery.cpp)
target_link_libraries(test_crash_recovery PRIVATE shellforge_ui Qt6::Test shellforge_warnings)
target_compile_definitions(test_crash_recovery PRIVATE SHELLFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME ui.crash_recovery COMMAND ${SHELLFORGE_XVFB} $<TARGET_FILE:test_crash_recovery>)

add_test(NAME ui.gui_starts_and_quits
  COMMAND ${SHELLFORGE_XVFB} $<TARGET_FILE:shellforge> --quit-after 1500)
# Exit code 0 alone would also accept a window whose viewport never got a context.
set_tests_properties(ui.gui_starts_and_quits PROPERTIES
  FAIL_REGULAR_EXPRESSION "OpenGL initialization failed;QOpenGLWidget: Failed")

set(SHELLFORGE_NO_DISPLAY env -u DISPLAY -u WAYLAND_DISPLAY)
add_test(NAME ui.gui_version COMMAND ${SHELLFORGE_NO_DISPLAY} $<TARGET_FILE:shellforge> --version)
set_tests_properties(ui.gui_version PROPERTIES
  PASS_REGULAR_EXPRESSION "^shellforge ${PROJECT_VERSION}\n$")

add_test(NAME ui.gui_help COMMAND ${SHELLFORGE_NO_DISPLAY} $<TARGET_FILE:shellforge> --help)
set_tests_properties(ui.gui_help PROPERTIES PASS_REGULAR_EXPRESSION "Usage: shellforge")

# Usage errors must exit with 2 exactly, so the shell checks the code.
add_test(NAME ui.gui_unknown_option
  COMMAND ${SHELLFORGE_NO_DISPLAY} sh -c "\"$0\" --no-such-option; test $? -eq 2"
          $<TARGET_FILE:shellforge>)
add_test(NAME ui.gui_select_needs_screenshot
  COMMAND ${SHELLFORGE_NO_DISPLAY} sh -c "\"$0\" --select deck model.json; test $? -eq 2"
          $<TARGET_FILE:shellforge>)

set_tests_properties(ui.gui_version ui.gui_help ui.gui_unknown_option ui.gui_select_needs_screenshot
  PROPERTIES LABELS ui TIMEOUT 60 ENVIRONMENT "QT_QPA_PLATFORM=xcb")
# In sanitizer builds LeakSanitizer reports allocations that libdbus and unloaded Qt plugins
# never free, which no ShellForge code can fix; ASan's memory-error checks stay on.
# XDG_CONFIG_HOME: settings, recent files and the autosave file stay inside the build tree.
set_tests_properties(ui.main_window ui.creation_tools ui.pattern_tools ui.messages ui.gui_starts_and_quits ui.crash_recovery
  PROPERTIES LABELS ui TIMEOUT 180
  ENVIRONMENT "QT_QPA_PLATFORM=xcb;LSAN_OPTIONS=detect_leaks=0;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config")
# xvfb-run -a picks a free display number racily: never start two at once under ctest -j.
set_tests_properties(ui.main_window ui.creation_tools ui.pattern_tools ui.messages ui.gui_starts_and_quits ui.crash_recovery PROPERTIES RESOURCE_LOCK xvfb)

# README's tutorial (a column on a pontoon) on the real window; SHELLFORGE_TUTORIAL_SHOTS=<folder>
# saves its pictures.
add_executable(test_tutorial test_tutorial.cpp)
target_link_libraries(test_tutorial PRIVATE shellforge_ui Qt6::Test shellforge_warnings)
target_compile_definitions(test_tutorial PRIVATE SHELLFORGE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_tutorial shellforge-cli)
add_test(NAME ui.tutorial COMMAND ${SHELLFORGE_XVFB} $<TARGET_FILE:test_tutorial>)
set_tests_properties(ui.tutorial PROPERTIES LABELS ui TIMEOUT 180 RESOURCE_LOCK xvfb
  ENVIRONMENT "QT_QPA_PLATFORM=xcb;LSAN_OPTIONS=detect_leaks=0;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config")

# The frontal size field edited in the Properties panel (issue 11 item 9).
add_executable(test_size_panel test_size_panel.cpp)
target_link_libraries(test_size_panel PRIVATE shellforge_ui Qt6::Test shellforge_warnings)
add_test(NAME ui.size_panel COMMAND ${SHELLFORGE_XVFB} $<TARGET_FILE:test_size_panel>)
set_tests_properties(ui.size_panel PROPERTIES LABELS ui TIMEOUT 180 RESOURCE_LOCK xvfb
  ENVIRONMENT "QT_QPA_PLATFORM=xcb;LSAN_OPTIONS=detect_leaks=0;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config")
