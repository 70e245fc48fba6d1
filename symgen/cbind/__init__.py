"""The one binding of the C runtime (runtime_c/): build.py compiles it, library.py loads a
build and reads what it says about itself, planner.py and playback.py drive the planner
and the playback through opaque buffers and the field tables."""
