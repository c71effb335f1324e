# strand_add_model(<name> SOURCES <files...> [TESTS <files...>])
#
# Builds one physics model as
#   strand_<name>_obj   an OBJECT library with the model and its embedded default.toml,
#   strand_<name>       the MODULE loaded by `runner --model <name>` (file strand_<name>.so),
#   test_<name>         its doctest suite, linked against the OBJECT library and strand::test_support
#                       (doctest's main, strand/testing.hpp), labelled <name>; built when
#                       strand::test_support exists (in tree: STRAND_BUILD_TESTS; out of tree:
#                       find_package(strand) found doctest and an install that has it).
function(strand_add_model name)
  cmake_parse_arguments(ARG "" "" "SOURCES;TESTS" ${ARGN})
  set(toml "${CMAKE_CURRENT_SOURCE_DIR}/default.toml")
  set(embedded "${CMAKE_CURRENT_BINARY_DIR}/${name}_default_toml.cpp")
  file(READ "${toml}" content)
  file(WRITE "${embedded}.tmp"
       "// Generated from ${toml}; do not edit.\n"
       "extern const char strand_${name}_default_toml[];\n"
       "const char strand_${name}_default_toml[] = R\"strand_toml(${content})strand_toml\";\n")
  file(COPY_FILE "${embedded}.tmp" "${embedded}" ONLY_IF_DIFFERENT)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${toml}")

  add_library(strand_${name}_obj OBJECT ${ARG_SOURCES} "${embedded}")
  target_link_libraries(strand_${name}_obj PUBLIC strand::kernel)
  target_compile_definitions(strand_${name}_obj PUBLIC STRAND_MODEL_NAME="${name}")

  add_library(strand_${name} MODULE $<TARGET_OBJECTS:strand_${name}_obj>)
  target_link_libraries(strand_${name} PRIVATE strand::kernel)
  set_target_properties(strand_${name} PROPERTIES PREFIX "" OUTPUT_NAME "strand_${name}"
                        LIBRARY_OUTPUT_DIRECTORY "${STRAND_PLUGIN_OUTPUT_DIR}")
  install(TARGETS strand_${name} LIBRARY DESTINATION "${STRAND_PLUGIN_SUBDIR}")

  if(ARG_TESTS AND TARGET strand::test_support)
    add_executable(test_${name} ${ARG_TESTS})
    target_link_libraries(test_${name} PRIVATE strand_${name}_obj strand::test_support)
    add_dependencies(test_${name} strand_${name})
    doctest_discover_tests(test_${name} ADD_LABELS 1)
  endif()
endfunction()
