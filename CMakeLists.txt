cmake_minimum_required(VERSION 3.12)
project(mscr_planner C CXX)

# The C core, the `mscr` tool and the core's tests build with plain CMake and GSL. The ROS node, its messages and
# its rostests are added when catkin is found, unless MSCR_WITH_ROS is OFF.
option(MSCR_WITH_ROS "Build the ROS node, messages and rostests (needs catkin)" ON)
option(MSCR_WITH_OPENMP "Evaluate designs in parallel with OpenMP" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Wpedantic)

# AddressSanitizer and UndefinedBehaviorSanitizer over everything this build compiles; undefined behaviour stops the
# program instead of printing and going on, so that a test fails on it. See docs/quality.md.
option(MSCR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (any UB is fatal)" OFF)
# The libFuzzer targets of test/fuzz (clang only); they imply the sanitizers.
option(MSCR_FUZZ "Build the fuzz targets of test/fuzz with clang's libFuzzer (implies MSCR_SANITIZE)" OFF)
if(MSCR_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MSCR_FUZZ needs clang (configure with -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  set(MSCR_SANITIZE ON)
  # Coverage for the fuzzers in every object; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MSCR_SANITIZE)
  # This build usually lives inside the source tree (build-sanitize/); catkin_lint and catkin skip a folder that holds
  # CATKIN_IGNORE, as they skip build/.
  file(WRITE ${CMAKE_BINARY_DIR}/CATKIN_IGNORE "")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  string(APPEND CMAKE_EXE_LINKER_FLAGS " -fsanitize=address,undefined")
  string(APPEND CMAKE_SHARED_LINKER_FLAGS " -fsanitize=address,undefined")
endif()
# M_PI and the POSIX calls (rename, fsync, clock_gettime) under strict C11.
add_compile_definitions(_DEFAULT_SOURCE)

set(MSCR_ROS OFF)
if(MSCR_WITH_ROS)
  # Probe first, so that a machine without ROS still builds the core; then require the components.
  #catkin_lint: ignore_once missing_required
  find_package(catkin QUIET)
  if(catkin_FOUND)
    find_package(catkin REQUIRED COMPONENTS
      actionlib actionlib_msgs diagnostic_msgs geometry_msgs message_generation nav_msgs roscpp std_msgs
      tf2_geometry_msgs tf2_ros visualization_msgs)
    set(MSCR_ROS ON)
  else()
    message(STATUS "catkin not found: building the core, the mscr tool and the core tests without ROS")
  endif()
endif()

# CMake has shipped FindGSL since 3.2; the ROS cmake_modules package that catkin_lint asks for is not needed.
#catkin_lint: ignore_once missing_cmake_modules
find_package(GSL REQUIRED)
find_package(Threads REQUIRED)
# The navigation system's calibration and limits files are read with libyaml (Debian libyaml-dev, rosdep key yaml).
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
set(MSCR_OPENMP_LIB "")
if(MSCR_WITH_OPENMP)
  find_package(OpenMP COMPONENTS C)
  if(OpenMP_C_FOUND)
    set(MSCR_OPENMP_LIB OpenMP::OpenMP_C)
  endif()
endif()

if(MSCR_ROS)
  add_message_files(DIRECTORY msg FILES FieldCommand.msg FieldTrajectory.msg FieldWaypoint.msg)
  add_message_files(DIRECTORY msg FILES CoilCurrents.msg)
  add_message_files(DIRECTORY msg FILES SimSnap.msg)
  add_message_files(DIRECTORY msg FILES ModelEstimate.msg)
  add_service_files(DIRECTORY srv FILES Contact.srv Plan.srv Predict.srv Reach.srv Workspace.srv)
  add_action_files(DIRECTORY action FILES ExecuteFieldTrajectory.action)
  add_action_files(DIRECTORY action FILES ReachTarget.action)
  generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs nav_msgs std_msgs)
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES mscr_core
    CATKIN_DEPENDS actionlib actionlib_msgs diagnostic_msgs geometry_msgs message_runtime nav_msgs roscpp std_msgs
                   visualization_msgs
  )
endif()

# ---------------------------------------------------------------------------------------------------------------
# Core library (no ROS)
# ---------------------------------------------------------------------------------------------------------------
# The core in four wings: base (statuses, numbers, files, clock, hash), model (material, rod, shots, the two steps,
# stability in and out of the plane, equilibria, 3-D geometry), planning (reach, force, maps, outlines, reach and
# maps in space) and design (score, GA, design files, certify). Their private headers are seen by the core, its
# tests, benchmarks and fuzz targets, never installed.
file(GLOB MSCR_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*/*.c)
set(MSCR_CORE_PRIVATE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/base ${CMAKE_CURRENT_SOURCE_DIR}/src/core/model
    ${CMAKE_CURRENT_SOURCE_DIR}/src/core/planning ${CMAKE_CURRENT_SOURCE_DIR}/src/core/design)
# The fifth wing, system: the navigation system's coils, its forward and backward models and its feasible fields.
list(APPEND MSCR_CORE_PRIVATE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/system)
add_library(mscr_core ${MSCR_CORE_SOURCES})
target_include_directories(mscr_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${MSCR_CORE_PRIVATE_DIRS})
target_link_libraries(mscr_core PUBLIC GSL::gsl m ${MSCR_OPENMP_LIB})
target_link_libraries(mscr_core PRIVATE PkgConfig::YAML)
set_target_properties(mscr_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---------------------------------------------------------------------------------------------------------------
# The mscr command-line tool
# ---------------------------------------------------------------------------------------------------------------
file(GLOB MSCR_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/tool/*.c)
add_executable(mscr ${MSCR_TOOL_SOURCES})
target_link_libraries(mscr PRIVATE mscr_core)

# ---------------------------------------------------------------------------------------------------------------
# MPI (optional): `mscr certify` under mpirun shares the design space between ranks. Without MPI the package builds
# and `mscr certify` runs in one process.
# ---------------------------------------------------------------------------------------------------------------
find_package(MPI COMPONENTS C QUIET)
if(MPI_C_FOUND)
  set(MSCR_MPI_DEFAULT ON)
else()
  set(MSCR_MPI_DEFAULT OFF)
endif()
option(MSCR_WITH_MPI "Build mscr certify with MPI (default: ON when MPI is found)" ${MSCR_MPI_DEFAULT})
if(MSCR_WITH_MPI)
  if(NOT MPI_C_FOUND)
    message(FATAL_ERROR "MSCR_WITH_MPI is ON but no MPI for C was found (install libopenmpi-dev)")
  endif()
  target_link_libraries(mscr PRIVATE MPI::MPI_C)
  target_compile_definitions(mscr PRIVATE TOOL_HAVE_MPI=1)
  message(STATUS "mscr certify: MPI ${MPI_C_VERSION} (${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "mscr certify: built without MPI")
endif()

# ---------------------------------------------------------------------------------------------------------------
# Benchmarks (run on demand: see README "Benchmarks")
# ---------------------------------------------------------------------------------------------------------------
file(GLOB MSCR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.c)
foreach(src ${MSCR_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mscr_core Threads::Threads)
  # Some benchmarks time private kernels, as the core tests check them.
  target_include_directories(${name} PRIVATE ${MSCR_CORE_PRIVATE_DIRS})
endforeach()

# ---------------------------------------------------------------------------------------------------------------
# Core tests (plain ctest executables, no ROS)
# ---------------------------------------------------------------------------------------------------------------
enable_testing()
if(NOT TARGET tests)
  add_custom_target(tests)
endif()
file(GLOB MSCR_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/core/test_*.c)
list(FILTER MSCR_CORE_TESTS EXCLUDE REGEX "/test_scratch\\.c$")
foreach(src ${MSCR_CORE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # Threads: the cancellation test stops a computation from a second thread.
  target_link_libraries(${name} PRIVATE mscr_core Threads::Threads)
  # The core tests may check private kernels against brute force, as GSL's own tests do.
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test/core ${MSCR_CORE_PRIVATE_DIRS})
  add_test(NAME core.${name} COMMAND ${name})
  add_dependencies(tests ${name})
endforeach()
# test_scratch checks that no solve allocates: the linker routes the core's malloc, calloc and realloc through its
# counters. --wrap only reaches the objects linked into the executable, so the test is built from the core's sources
# itself: mscr_core is a shared library in a catkin build.
add_executable(test_scratch ${CMAKE_CURRENT_SOURCE_DIR}/test/core/test_scratch.c ${MSCR_CORE_SOURCES})
target_include_directories(test_scratch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${MSCR_CORE_PRIVATE_DIRS}
  ${CMAKE_CURRENT_SOURCE_DIR}/test/core)
target_link_libraries(test_scratch PRIVATE GSL::gsl m ${MSCR_OPENMP_LIB} "-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc")
target_link_libraries(test_scratch PRIVATE PkgConfig::YAML)
add_test(NAME core.test_scratch COMMAND test_scratch)
add_dependencies(tests test_scratch)
# Tests of the command-line tool: exit codes, JSON contract, error lines.
file(GLOB MSCR_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/cli/test_*.sh)
foreach(script ${MSCR_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:mscr> ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
add_dependencies(tests mscr)

# ---------------------------------------------------------------------------------------------------------------
# Fuzz targets (MSCR_FUZZ): each is a libFuzzer program test/fuzz/fuzz_<name>.c with its seed corpus in
# test/fuzz/<name>/, and a short bounded run of it is a ctest test. A new target is one line below:
#   mscr_fuzz_target(<name> <sources...> [LIBS <libraries...>])
# ---------------------------------------------------------------------------------------------------------------
if(MSCR_FUZZ)
  set(MSCR_FUZZ_SECONDS 5 CACHE STRING "Seconds of each fuzz target's run under ctest")
  function(mscr_fuzz_target name)
    cmake_parse_arguments(FUZZ "" "" "LIBS" ${ARGN})
    add_executable(fuzz_${name} ${FUZZ_UNPARSED_ARGUMENTS})
    target_link_libraries(fuzz_${name} PRIVATE mscr_core ${FUZZ_LIBS})
    target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/tool ${MSCR_CORE_PRIVATE_DIRS})
    set_property(TARGET fuzz_${name} APPEND_STRING PROPERTY LINK_FLAGS " -fsanitize=fuzzer")
    add_test(NAME fuzz.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/fuzz.sh --target
             $<TARGET_FILE:fuzz_${name}> ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/${name} ${MSCR_FUZZ_SECONDS})
    add_dependencies(tests fuzz_${name})
  endfunction()
  set(F ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz)
  mscr_fuzz_target(design_load ${F}/fuzz_design_load.c)
  mscr_fuzz_target(cli_numbers ${F}/fuzz_cli_numbers.c ${CMAKE_CURRENT_SOURCE_DIR}/src/tool/options.c
                   ${CMAKE_CURRENT_SOURCE_DIR}/src/tool/error.c)
  mscr_fuzz_target(phi_list ${F}/fuzz_phi_list.c)
  mscr_fuzz_target(certify_checkpoint ${F}/fuzz_certify_checkpoint.c)
  mscr_fuzz_target(system ${F}/fuzz_system.c)
  # The node's parameter check needs xmlrpcpp (part of the ROS packages), not roscpp nor catkin.
  find_library(MSCR_XMLRPCPP_LIBRARY xmlrpcpp)
  find_path(MSCR_XMLRPCPP_INCLUDE_DIR xmlrpcpp/XmlRpcValue.h)
  if(MSCR_XMLRPCPP_LIBRARY AND MSCR_XMLRPCPP_INCLUDE_DIR)
    mscr_fuzz_target(node_parameters ${F}/fuzz_node_parameters.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/node/parameters.cpp
                     LIBS ${MSCR_XMLRPCPP_LIBRARY})
    target_include_directories(fuzz_node_parameters PRIVATE ${MSCR_XMLRPCPP_INCLUDE_DIR} ${F}
                               ${CMAKE_CURRENT_SOURCE_DIR}/src/node)
  else()
    message(STATUS "xmlrpcpp not found: no fuzz target for the node's parameters")
  endif()
endif()

# ---------------------------------------------------------------------------------------------------------------
# ROS node and rostests
# ---------------------------------------------------------------------------------------------------------------
if(MSCR_ROS)
  include(${CMAKE_CURRENT_SOURCE_DIR}/src/node/ros.cmake)
endif()

# ---------------------------------------------------------------------------------------------------------------
# Under the sanitizers every report goes to a file of its own in sanitizer-reports/ as well as failing its program,
# so that a report is seen even where a test looks only at an exit status (mscr's exit 1 is also "no solution").
# The test sanitizer.reports runs after all the others and fails when any report was written.
# ---------------------------------------------------------------------------------------------------------------
if(MSCR_SANITIZE)
  set(MSCR_SANITIZER_REPORTS ${CMAKE_BINARY_DIR}/sanitizer-reports)
  set(MSCR_SANITIZER_SUPP ${CMAKE_CURRENT_SOURCE_DIR}/test/sanitizer)
  set(MSCR_ASAN_OPTIONS "detect_leaks=1:abort_on_error=0:log_path=${MSCR_SANITIZER_REPORTS}/asan")
  set(MSCR_SANITIZER_ENV
    "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:log_path=${MSCR_SANITIZER_REPORTS}/ubsan"
    "LSAN_OPTIONS=suppressions=${MSCR_SANITIZER_SUPP}/lsan.supp:print_suppressions=0")
  get_property(MSCR_ALL_TESTS DIRECTORY PROPERTY TESTS)
  foreach(t ${MSCR_ALL_TESTS})
    if(t MATCHES "^fuzz\\.")
      # libFuzzer reports its findings itself and saves the input; it needs the reports on stderr.
      set_property(TEST ${t} PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1"
        "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
    elseif(t STREQUAL "cli.test_certify")
      # Open MPI's leaks are matched by library name, which needs full stacks (test/sanitizer/lsan.supp).
      set_property(TEST ${t} PROPERTY ENVIRONMENT "ASAN_OPTIONS=${MSCR_ASAN_OPTIONS}:fast_unwind_on_malloc=0"
        ${MSCR_SANITIZER_ENV})
    else()
      set_property(TEST ${t} PROPERTY ENVIRONMENT "ASAN_OPTIONS=${MSCR_ASAN_OPTIONS}" ${MSCR_SANITIZER_ENV})
    endif()
    set_property(TEST ${t} PROPERTY FIXTURES_REQUIRED sanitizer_reports)
  endforeach()
  add_test(NAME sanitizer.clear COMMAND ${CMAKE_COMMAND} -E remove_directory ${MSCR_SANITIZER_REPORTS})
  add_test(NAME sanitizer.reports COMMAND bash -c
    "if ls -A \"$1\" 2>/dev/null | grep -q .; then echo \"sanitizer reports in $1:\"; cat \"$1\"/*; exit 1; fi; echo 'no sanitizer report'"
    _ ${MSCR_SANITIZER_REPORTS})
  set_tests_properties(sanitizer.clear PROPERTIES FIXTURES_SETUP sanitizer_reports)
  set_tests_properties(sanitizer.reports PROPERTIES FIXTURES_CLEANUP sanitizer_reports)
endif()
