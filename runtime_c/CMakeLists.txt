# symgen runtime: the static library `symgen_runtime` (C99, no allocation).
#   add_subdirectory(path/to/runtime_c)            then link against symgen_runtime
#   -DSYMGEN_RUNTIME_FLOAT=ON                       single precision (SYMGEN_USE_FLOAT)
#   -DSYMGEN_RUNTIME_MAX_N=<n>                      planner sized for at most n joints
#   -DSYMGEN_RUNTIME_MAX_EE=<k> -DSYMGEN_RUNTIME_MAX_M=<m>  end effectors, task rows
#   -DSYMGEN_RUNTIME_TESTS=ON                       build the unit tests (ctest)
cmake_minimum_required(VERSION 3.13)
project(symgen_runtime C)

option(SYMGEN_RUNTIME_FLOAT "Build the runtime in single precision" OFF)
set(SYMGEN_RUNTIME_MAX_N "12" CACHE STRING "Largest number of joints the planner is sized for")
set(SYMGEN_RUNTIME_MAX_EE "1" CACHE STRING "Most end effectors the planner is sized for")
set(SYMGEN_RUNTIME_MAX_M "6" CACHE STRING "Most task rows the planner is sized for")
option(SYMGEN_RUNTIME_TESTS "Build the runtime unit tests" OFF)

# The sources: the one list in sources.mk (its lines "    src/<file>.c \\"; the trailing
# backslash escapes CMake's list separator, hence one MATCHALL over the matched lines).
file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/sources.mk" SYMGEN_RUNTIME_SOURCE_LINES REGEX "^[ \t]+src/[A-Za-z0-9_]+\\.c")
string(REGEX MATCHALL "src/[A-Za-z0-9_]+\\.c" SYMGEN_RUNTIME_SOURCE_NAMES "${SYMGEN_RUNTIME_SOURCE_LINES}")
set(SYMGEN_RUNTIME_SOURCES "")
foreach(src IN LISTS SYMGEN_RUNTIME_SOURCE_NAMES)
  list(APPEND SYMGEN_RUNTIME_SOURCES "${CMAKE_CURRENT_LIST_DIR}/${src}")
endforeach()
if(NOT SYMGEN_RUNTIME_SOURCES)
  message(FATAL_ERROR "no sources found in ${CMAKE_CURRENT_LIST_DIR}/sources.mk")
endif()
add_library(symgen_runtime STATIC ${SYMGEN_RUNTIME_SOURCES})
set_target_properties(symgen_runtime PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(symgen_runtime PUBLIC "${CMAKE_CURRENT_LIST_DIR}/include"
                           PRIVATE "${CMAKE_CURRENT_LIST_DIR}/src")
# The sizes are properties of the target, read when the build files are written: a robot's
# generated CMakeLists.txt added after this one raises them (several robots in one firmware:
# the largest of each, on the first configure).
# The precision likewise: a float robot's CMakeLists.txt added after this one sets it.
set_target_properties(symgen_runtime PROPERTIES SYMGEN_MAX_N "${SYMGEN_RUNTIME_MAX_N}"
                      SYMGEN_MAX_EE "${SYMGEN_RUNTIME_MAX_EE}" SYMGEN_MAX_M "${SYMGEN_RUNTIME_MAX_M}"
                      SYMGEN_FLOAT "${SYMGEN_RUNTIME_FLOAT}")
target_compile_definitions(symgen_runtime PUBLIC
                           "SYMGEN_MAX_N=$<TARGET_PROPERTY:symgen_runtime,SYMGEN_MAX_N>"
                           "SYMGEN_MAX_EE=$<TARGET_PROPERTY:symgen_runtime,SYMGEN_MAX_EE>"
                           "SYMGEN_MAX_M=$<TARGET_PROPERTY:symgen_runtime,SYMGEN_MAX_M>"
                           "$<$<BOOL:$<TARGET_PROPERTY:symgen_runtime,SYMGEN_FLOAT>>:SYMGEN_USE_FLOAT>")
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(symgen_runtime PRIVATE
    -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wdouble-promotion -ffp-contract=off)
endif()
find_library(SYMGEN_LIBM m)
if(SYMGEN_LIBM)
  target_link_libraries(symgen_runtime PUBLIC ${SYMGEN_LIBM})
endif()

if(SYMGEN_RUNTIME_TESTS)
  if(NOT EXISTS "${CMAKE_CURRENT_LIST_DIR}/tests/toy_model.c")
    message(FATAL_ERROR "SYMGEN_RUNTIME_TESTS: this copy of the runtime (${CMAKE_CURRENT_LIST_DIR}) has no tests/ "
                        "folder (a generated folder's symgen_runtime/ and the installed package ship the runtime "
                        "without its tests); build the tests from the symgen repository's runtime_c/")
  endif()
  enable_testing()
  file(GLOB SYMGEN_RUNTIME_TEST_SOURCES "${CMAKE_CURRENT_LIST_DIR}/tests/test_*.c")
  add_executable(symgen_runtime_tests ${SYMGEN_RUNTIME_TEST_SOURCES} tests/toy_model.c)
  set_target_properties(symgen_runtime_tests PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
  target_include_directories(symgen_runtime_tests PRIVATE "${CMAKE_CURRENT_LIST_DIR}/tests"
                             "${CMAKE_CURRENT_LIST_DIR}/src")
  target_link_libraries(symgen_runtime_tests PRIVATE symgen_runtime)
  add_test(NAME symgen_runtime_tests COMMAND symgen_runtime_tests)
endif()
