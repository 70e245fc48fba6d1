# The one list of the symgen runtime's sources (paths relative to runtime_c/). Read by
# symgen_runtime.mk (Make), CMakeLists.txt (file(STRINGS) + regex), the Python builder
# (lines matching ^\s+(src/\S+\.c)), runtime_c/tests/Makefile, target/, fuzz/ and the
# quality gates. One file per line; keep it sorted.
SYMGEN_RUNTIME_SOURCES := \
    src/symgen_abi.c \
    src/symgen_common.c \
    src/symgen_dls.c \
    src/symgen_linalg.c \
    src/symgen_planner.c \
    src/symgen_playback.c \
    src/symgen_profile.c \
    src/symgen_quat.c \
    src/symgen_rotation.c \
    src/symgen_trig.c
