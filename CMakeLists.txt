# ravac - CMake build. The plain Makefile stays the reference build (`make test`);
# this file adds an installable package (CMake config + pkg-config) and the same tests
# under ctest.
#
#   cmake -S . -B build-cmake -DCMAKE_BUILD_TYPE=Release
#   cmake --build build-cmake && (cd build-cmake && ctest --output-on-failure)
#   cmake --install build-cmake --prefix /some/prefix
#
# Targets: ravac::ravac         header only (INTERFACE); define RAVAC_IMPLEMENTATION yourself
#          ravac::ravac_shared  libravac.so built from ravac.c, only the public API exported
cmake_minimum_required(VERSION 3.16)

# The version lives in one place: the RAVAC_VERSION_* macros of ravac.h.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/ravac.h" _ravac_version_lines
     REGEX "^#define RAVAC_VERSION_(MAJOR|MINOR|PATCH)[ \t]+[0-9]+")
foreach(_part MAJOR MINOR PATCH)
  set(_ravac_version_${_part} "")
  foreach(_line IN LISTS _ravac_version_lines)
    if(_line MATCHES "^#define RAVAC_VERSION_${_part}[ \t]+([0-9]+)")
      set(_ravac_version_${_part} "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  if(_ravac_version_${_part} STREQUAL "")
    message(FATAL_ERROR "ravac: RAVAC_VERSION_${_part} not found in ravac.h")
  endif()
endforeach()

project(ravac
  VERSION ${_ravac_version_MAJOR}.${_ravac_version_MINOR}.${_ravac_version_PATCH}
  DESCRIPTION "Partial 3-D shape correspondence from shape extremities (single-header C99)"
  LANGUAGES C CXX)

# PROJECT_IS_TOP_LEVEL needs CMake 3.21.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(RAVAC_IS_TOP_LEVEL ON)
else()
  set(RAVAC_IS_TOP_LEVEL OFF)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(CheckLibraryExists)

# The implementation uses <math.h>; on most Unix systems that means -lm.
check_library_exists(m sqrt "" RAVAC_HAVE_LIBM)
if(RAVAC_HAVE_LIBM)
  set(RAVAC_LIBM m)
else()
  set(RAVAC_LIBM "")
endif()

# Test prerequisites (header only, both).
find_path(DOCTEST_INCLUDE doctest/doctest.h)
find_path(TINYOBJLOADER_INCLUDE tiny_obj_loader.h)
if(RAVAC_IS_TOP_LEVEL AND DOCTEST_INCLUDE AND TINYOBJLOADER_INCLUDE)
  set(_ravac_tests_default ON)
else()
  set(_ravac_tests_default OFF)
endif()

option(RAVAC_BUILD_SHARED "Build libravac (shared library from ravac.c)" ${RAVAC_IS_TOP_LEVEL})
option(RAVAC_BUILD_TESTS "Build the doctest suite and the compile checks" ${_ravac_tests_default})
option(RAVAC_INSTALL "Generate install rules" ${RAVAC_IS_TOP_LEVEL})

set(RAVAC_WARNINGS -Wall -Wextra -Wpedantic -Werror)

# --- header-only target -----------------------------------------------------------------
add_library(ravac INTERFACE)
add_library(ravac::ravac ALIAS ravac)
target_include_directories(ravac INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ravac INTERFACE c_std_99)
if(RAVAC_LIBM)
  target_link_libraries(ravac INTERFACE ${RAVAC_LIBM})
endif()
set(_ravac_export_targets ravac)

# --- shared library ---------------------------------------------------------------------
if(RAVAC_BUILD_SHARED)
  add_library(ravac_shared SHARED ravac.c)
  add_library(ravac::ravac_shared ALIAS ravac_shared)
  target_link_libraries(ravac_shared PUBLIC ravac)
  # ravac.h keeps a predefined RAVAC_API (#ifndef RAVAC_API): only the public API is
  # exported, everything else is hidden. Consumers see the default (extern).
  target_compile_definitions(ravac_shared PRIVATE
    "RAVAC_API=__attribute__((visibility(\"default\"))) extern")
  set_target_properties(ravac_shared PROPERTIES
    OUTPUT_NAME ravac
    EXPORT_NAME ravac_shared
    C_STANDARD 99
    C_STANDARD_REQUIRED ON
    C_EXTENSIONS OFF
    C_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR})
  target_compile_options(ravac_shared PRIVATE ${RAVAC_WARNINGS})
  list(APPEND _ravac_export_targets ravac_shared)
endif()

# --- tests ------------------------------------------------------------------------------
if(RAVAC_BUILD_TESTS)
  if(NOT DOCTEST_INCLUDE)
    message(FATAL_ERROR "RAVAC_BUILD_TESTS: doctest/doctest.h not found (doctest-dev)")
  endif()
  if(NOT TINYOBJLOADER_INCLUDE)
    message(FATAL_ERROR "RAVAC_BUILD_TESTS: tiny_obj_loader.h not found (libtinyobjloader-dev)")
  endif()
  enable_testing()
  find_package(Threads REQUIRED)

  # The implementation, compiled once as C99 (the Makefile's build/ravac.o).
  add_library(ravac_objects OBJECT ravac.c)
  target_link_libraries(ravac_objects PUBLIC ravac)
  set_target_properties(ravac_objects PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(ravac_objects PRIVATE ${RAVAC_WARNINGS})

  # The doctest suite: the Makefile's TEST_SRC is tests/test_*.cpp (main and util included).
  file(GLOB RAVAC_TEST_SOURCES CONFIGURE_DEPENDS
    "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.cpp")
  list(SORT RAVAC_TEST_SOURCES)
  add_executable(ravac-tests ${RAVAC_TEST_SOURCES})
  target_include_directories(ravac-tests PRIVATE
    "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/examples")
  target_include_directories(ravac-tests SYSTEM PRIVATE
    "${DOCTEST_INCLUDE}" "${TINYOBJLOADER_INCLUDE}")
  set_target_properties(ravac-tests PROPERTIES
    CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(ravac-tests PRIVATE ${RAVAC_WARNINGS})
  target_link_libraries(ravac-tests PRIVATE ravac_objects Threads::Threads)
  # The tests find the corpus at ../shared/data relative to the project root.
  add_test(NAME ravac-tests COMMAND ravac-tests
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")

  # RAVAC_STATIC: a private copy of the implementation in one C file.
  add_executable(ravac-check-static tests/check_static.c)
  target_link_libraries(ravac-check-static PRIVATE ravac)
  set_target_properties(ravac-check-static PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(ravac-check-static PRIVATE ${RAVAC_WARNINGS})
  add_test(NAME check-static COMMAND ravac-check-static)

  # The declarations alone as C++, linked against the C implementation.
  add_executable(ravac-check-declarations tests/check_declarations.cpp)
  target_link_libraries(ravac-check-declarations PRIVATE ravac_objects)
  set_target_properties(ravac-check-declarations PROPERTIES
    CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(ravac-check-declarations PRIVATE ${RAVAC_WARNINGS})
  add_test(NAME check-declarations COMMAND ravac-check-declarations)

  # The README's minimal example (make test runs it too).
  add_executable(ravac-minimal examples/minimal.c)
  target_link_libraries(ravac-minimal PRIVATE ravac_objects)
  set_target_properties(ravac-minimal PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(ravac-minimal PRIVATE ${RAVAC_WARNINGS})
  add_test(NAME minimal-example COMMAND ravac-minimal)

  # The shared library exports the public API and nothing else (make test runs it too).
  if(RAVAC_BUILD_SHARED)
    add_test(NAME check-symbols COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/tests/check_symbols.sh"
      "$<TARGET_FILE:ravac_shared>")
  endif()
endif()

# --- install ----------------------------------------------------------------------------
if(RAVAC_INSTALL)
  set(RAVAC_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/ravac")

  install(FILES ravac.h DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/ravac.hpp")
    install(FILES ravac.hpp DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  endif()

  install(TARGETS ${_ravac_export_targets} EXPORT ravacTargets
    LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
  install(EXPORT ravacTargets
    NAMESPACE ravac::
    DESTINATION "${RAVAC_CMAKE_DIR}")

  configure_package_config_file(cmake/ravacConfig.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/ravacConfig.cmake"
    INSTALL_DESTINATION "${RAVAC_CMAKE_DIR}")
  write_basic_package_version_file(
    "${CMAKE_CURRENT_BINARY_DIR}/ravacConfigVersion.cmake"
    VERSION ${PROJECT_VERSION}
    COMPATIBILITY SameMajorVersion)
  install(FILES
    "${CMAKE_CURRENT_BINARY_DIR}/ravacConfig.cmake"
    "${CMAKE_CURRENT_BINARY_DIR}/ravacConfigVersion.cmake"
    DESTINATION "${RAVAC_CMAKE_DIR}")

  # pkg-config (only with the shared library: its Libs name -lravac). The file is written
  # at install time, so `cmake --install --prefix P` gets prefix=P, not the configure-time
  # CMAKE_INSTALL_PREFIX.
  if(RAVAC_BUILD_SHARED)
    # (the \\\$ survives into the install script as \$, which leaves ${prefix} for pkg-config)
    if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
      set(_ravac_pc_includedir "${CMAKE_INSTALL_INCLUDEDIR}")
    else()
      set(_ravac_pc_includedir "\\\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
    endif()
    if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
      set(_ravac_pc_libdir "${CMAKE_INSTALL_LIBDIR}")
    else()
      set(_ravac_pc_libdir "\\\${exec_prefix}/${CMAKE_INSTALL_LIBDIR}")
    endif()
    install(CODE "
      set(RAVAC_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
      set(RAVAC_PC_LIBDIR \"${_ravac_pc_libdir}\")
      set(RAVAC_PC_INCLUDEDIR \"${_ravac_pc_includedir}\")
      set(RAVAC_PC_DESCRIPTION \"${PROJECT_DESCRIPTION}\")
      set(RAVAC_PC_VERSION \"${PROJECT_VERSION}\")
      configure_file(\"${CMAKE_CURRENT_SOURCE_DIR}/ravac.pc.in\"
                     \"${CMAKE_CURRENT_BINARY_DIR}/ravac.pc\" @ONLY)
    ")
    install(FILES "${CMAKE_CURRENT_BINARY_DIR}/ravac.pc"
      DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
  endif()
endif()
