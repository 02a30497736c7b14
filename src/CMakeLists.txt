# One CMake target per concern, each with its own include folder named after the module:
# #include "vantage/<module>/x.h", link vantage::<module>. What each may depend on is in
# docs/architecture.md and checked by scripts/check_modules.py.
add_subdirectory(core)
add_subdirectory(placement)
add_subdirectory(localization)
add_subdirectory(model)
add_subdirectory(schedule)
add_subdirectory(io)
# The modules above are the library's foundation; vision/, servo/ and sim/ (top level) build on
# core and model; the loop joins them, the report writes what a run produced, apps are the CLI.
