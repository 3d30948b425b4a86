# -DPLEXUS_SANITIZE=address,undefined (or address, or undefined): the whole build — framework,
# CLI, plugins, tests, fuzz targets — instrumented by the compiler's sanitizers.
# scripts/sanitize.sh configures build-sanitize/ so and runs the whole suite under it with the
# options and leak suppressions (cmake/lsan.supp) it needs.
#
# Two things make such a build agree with the libraries it loads that were built without it:
# - EIGEN_MALLOC_ALREADY_ALIGNED=1. Eigen's Memory.h switches off its "glibc's malloc is
#   already 16-byte aligned" path when __SANITIZE_ADDRESS__ is defined (GCC defines it under
#   -fsanitize=address) and then allocates with handmade_aligned_malloc, which keeps the
#   original pointer in the bytes before the block. Debian's PCL was compiled without ASan, so
#   its inline Eigen code allocates with plain malloc; a matrix PCL allocated and plexus frees
#   (or the reverse) then goes through handmade_aligned_free, which reads in front of a plain
#   malloc block: ASan's heap-buffer-overflow. Both sides on plain malloc agree again; the
#   alignment itself is unchanged (glibc's and ASan's malloc both give 16 bytes on x86-64).
# - PLEXUS_KEEP_PLUGINS_LOADED: plugin libraries are never unmapped (plugin_registry.cpp), so
#   LeakSanitizer's report at exit can still name their frames and suppressions can match.
set(PLEXUS_SANITIZE "" CACHE STRING
    "Sanitizers for the whole build: address, undefined, or address,undefined (empty: none)")
if(PLEXUS_FUZZ AND NOT PLEXUS_SANITIZE)
  set(PLEXUS_SANITIZE address,undefined)  # what the fuzz targets run under unless told otherwise
endif()
if(PLEXUS_SANITIZE)
  string(REPLACE "," ";" plexus_sanitizers "${PLEXUS_SANITIZE}")
  foreach(sanitizer IN LISTS plexus_sanitizers)
    if(NOT sanitizer MATCHES "^(address|undefined)$")
      message(FATAL_ERROR "PLEXUS_SANITIZE: '${sanitizer}' is not address or undefined "
                          "(give address, undefined or address,undefined)")
    endif()
  endforeach()
  list(JOIN plexus_sanitizers "," plexus_sanitize_flag)
  # Frame pointers: the stacks of reports and of leak suppressions are found through them.
  # No recovery: an undefined-behaviour report ends the process, so a test (or a fuzzer run)
  # fails on it instead of printing it and passing.
  add_compile_options(-fsanitize=${plexus_sanitize_flag} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  # As linker flags, not add_link_options: plexus_add_plugin sets its targets' LINK_OPTIONS
  # (-Wl,--no-undefined), which would drop directory link options from plugin links, and
  # GCC must see -fsanitize there to make each plugin need libasan/libubsan.
  foreach(kind EXE SHARED MODULE)
    string(APPEND CMAKE_${kind}_LINKER_FLAGS " -fsanitize=${plexus_sanitize_flag}")
  endforeach()
  add_compile_definitions(PLEXUS_KEEP_PLUGINS_LOADED)
  if("address" IN_LIST plexus_sanitizers)
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()

# Called once every target exists (the end of the top-level CMakeLists.txt). Clang links its
# sanitizer runtime (and libFuzzer) statically into executables only; a shared library takes
# their symbols from the executable when it is loaded, so plugins cannot be linked with
# -Wl,--no-undefined there. GCC links the shared libasan/libubsan into each plugin instead, and
# keeps the check.
function(plexus_sanitize_plugins)
  if(NOT PLEXUS_SANITIZE OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    return()
  endif()
  get_property(plugins GLOBAL PROPERTY PLEXUS_PLUGIN_TARGETS)
  foreach(plugin IN LISTS plugins)
    get_target_property(options ${plugin} LINK_OPTIONS)
    list(REMOVE_ITEM options "-Wl,--no-undefined")
    set_target_properties(${plugin} PROPERTIES LINK_OPTIONS "${options}")
  endforeach()
endfunction()
