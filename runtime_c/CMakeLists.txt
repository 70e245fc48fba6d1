# symgen runtime: the static library `symgen_runtime` (C99, no allocation).
#   add_subdirectory(path/to/runtime_c)            then link against symgen_runtime
#   -DSYMGEN_RUNTIME_FLOAT=ON                       single precision (SYMGEN_USE_FLOAT)
#   -DSYMGEN_RUNTIME_MAX_N=<n>                      planner sized for at most n joints
#   -DSYMGEN_RUNTIME_TESTS=ON                       build the unit tests (ctest)
cmake_minimum_required(VERSION 3.13)
project(symgen_runtime C)

option(SYMGEN_RUNTIME_FLOAT "Build the runtime in single precision" OFF)
set(SYMGEN_RUNTIME_MAX_N "12" CACHE STRING "Largest number of joints the planner is sized for")
option(SYMGEN_RUNTIME_TESTS "Build the runtime unit tests" OFF)

add_library(symgen_runtime STATIC
  src/symgen_abi.c
  src/symgen_dls.c
  src/symgen_linalg.c
  src/symgen_playback.c
  src/symgen_planner.c
  src/symgen_profile.c
  src/symgen_quat.c)
set_target_properties(symgen_runtime PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(symgen_runtime PUBLIC "${CMAKE_CURRENT_LIST_DIR}/include")
target_compile_definitions(symgen_runtime PUBLIC SYMGEN_MAX_N=${SYMGEN_RUNTIME_MAX_N})
if(SYMGEN_RUNTIME_FLOAT)
  target_compile_definitions(symgen_runtime PUBLIC SYMGEN_USE_FLOAT)
endif()
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(symgen_runtime PRIVATE
    -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wdouble-promotion -ffp-contract=off)
endif()
find_library(SYMGEN_LIBM m)
if(SYMGEN_LIBM)
  target_link_libraries(symgen_runtime PUBLIC ${SYMGEN_LIBM})
endif()

if(SYMGEN_RUNTIME_TESTS)
  enable_testing()
  add_executable(symgen_runtime_tests tests/test_runtime.c tests/toy_model.c)
  set_target_properties(symgen_runtime_tests PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
  target_include_directories(symgen_runtime_tests PRIVATE "${CMAKE_CURRENT_LIST_DIR}/tests")
  target_link_libraries(symgen_runtime_tests PRIVATE symgen_runtime)
  add_test(NAME symgen_runtime_tests COMMAND symgen_runtime_tests)
endif()
