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
# M_PI and the POSIX calls (rename, fsync, clock_gettime) under strict C11.
add_compile_definitions(_DEFAULT_SOURCE)

set(MSCR_ROS OFF)
if(MSCR_WITH_ROS)
  # Probe first, so that a machine without ROS still builds the core; then require the components.
  #catkin_lint: ignore_once missing_required
  find_package(catkin QUIET)
  if(catkin_FOUND)
    find_package(catkin REQUIRED COMPONENTS
      geometry_msgs message_generation nav_msgs roscpp std_msgs visualization_msgs)
    set(MSCR_ROS ON)
  else()
    message(STATUS "catkin not found: building the core, the mscr tool and the core tests without ROS")
  endif()
endif()

# CMake has shipped FindGSL since 3.2; the ROS cmake_modules package that catkin_lint asks for is not needed.
#catkin_lint: ignore_once missing_cmake_modules
find_package(GSL REQUIRED)
find_package(Threads REQUIRED)
set(MSCR_OPENMP_LIB "")
if(MSCR_WITH_OPENMP)
  find_package(OpenMP COMPONENTS C)
  if(OpenMP_C_FOUND)
    set(MSCR_OPENMP_LIB OpenMP::OpenMP_C)
  endif()
endif()

if(MSCR_ROS)
  add_message_files(DIRECTORY msg FILES FieldCommand.msg)
  add_service_files(DIRECTORY srv FILES Contact.srv Predict.srv Reach.srv Workspace.srv)
  generate_messages(DEPENDENCIES geometry_msgs nav_msgs std_msgs)
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES mscr_core
    CATKIN_DEPENDS geometry_msgs message_runtime nav_msgs roscpp std_msgs visualization_msgs
  )
endif()

# ---------------------------------------------------------------------------------------------------------------
# Core library (no ROS)
# ---------------------------------------------------------------------------------------------------------------
file(GLOB MSCR_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.c)
add_library(mscr_core ${MSCR_CORE_SOURCES})
target_include_directories(mscr_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/core)
target_link_libraries(mscr_core PUBLIC GSL::gsl m ${MSCR_OPENMP_LIB})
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
  target_compile_definitions(mscr PRIVATE MSCR_HAVE_MPI=1)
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
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/core)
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
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test/core ${CMAKE_CURRENT_SOURCE_DIR}/src/core)
  add_test(NAME core.${name} COMMAND ${name})
  add_dependencies(tests ${name})
endforeach()
# test_scratch checks that no solve allocates: the linker routes the core's malloc, calloc and realloc through its
# counters. --wrap only reaches the objects linked into the executable, so the test is built from the core's sources
# itself: mscr_core is a shared library in a catkin build.
add_executable(test_scratch ${CMAKE_CURRENT_SOURCE_DIR}/test/core/test_scratch.c ${MSCR_CORE_SOURCES})
target_include_directories(test_scratch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src/core
  ${CMAKE_CURRENT_SOURCE_DIR}/test/core)
target_link_libraries(test_scratch PRIVATE GSL::gsl m ${MSCR_OPENMP_LIB} "-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc")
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
# ROS node and rostests
# ---------------------------------------------------------------------------------------------------------------
if(MSCR_ROS)
  include(${CMAKE_CURRENT_SOURCE_DIR}/src/node/ros.cmake)
endif()
