# libFuzzer targets (SHELLFORGE_FUZZ=ON, clang only; scripts/fuzz configures build-fuzz and
# runs them). fuzz_model: the model reader, evaluation and report; fuzz_<format>: that
# format's readers on the file's bytes. Each is built with -fsanitize=fuzzer; the sanitizers
# (address, undefined) come from the build's CMAKE_CXX_FLAGS so the libraries have them too.
function(shellforge_fuzz_target name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} shellforge_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

shellforge_fuzz_target(fuzz_model shellforge_core fuzz_model.cpp)

# fuzz_reader_target(NAME EXTENSION [MESH] [SOUP]): which of the two reader families read it.
function(fuzz_reader_target name extension)
  cmake_parse_arguments(arg "MESH;SOUP" "" "" ${ARGN})
  shellforge_fuzz_target(${name} shellforge_io fuzz_reader.cpp)
  target_compile_definitions(${name} PRIVATE FUZZ_EXTENSION="${extension}"
    $<$<BOOL:${arg_MESH}>:FUZZ_MESH_READER> $<$<BOOL:${arg_SOUP}>:FUZZ_SOUP_READER>)
endfunction()

fuzz_reader_target(fuzz_obj .obj MESH SOUP)
fuzz_reader_target(fuzz_stl .stl MESH SOUP)
fuzz_reader_target(fuzz_msh .msh MESH)
fuzz_reader_target(fuzz_off .off SOUP)
fuzz_reader_target(fuzz_ply .ply SOUP)
fuzz_reader_target(fuzz_vrml .wrl SOUP)
fuzz_reader_target(fuzz_dxf .dxf SOUP)
