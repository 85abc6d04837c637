find_package(Catch2 2 REQUIRED)
include(Catch)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# One Catch2 main shared by every test executable.
add_library(fiberdem_catch_main STATIC catch_main.cpp)
target_link_libraries(fiberdem_catch_main PUBLIC Catch2::Catch2)

add_subdirectory(lib)
add_subdirectory(geometry)
add_subdirectory(app)
add_subdirectory(python)
