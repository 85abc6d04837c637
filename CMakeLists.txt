cmake_minimum_required(VERSION 3.25)
project(fiberdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FIBERDEM_NATIVE "Optimise for this machine's CPU (-march=native); off keeps any x86-64" OFF)

# Warnings live in one interface target that every target links (STYLE.md §1).
add_library(fiberdem_warnings INTERFACE)
# -Wno-psabi: GCC notes that 512-bit vectors (LanesOf<8>) pass by another convention with and
# without AVX-512. The hot loops inline all of LanesOf, so no such call exists; the CTest
# lanes_all_inlined checks it.
target_compile_options(fiberdem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-psabi)
if(FIBERDEM_NATIVE)
  target_compile_options(fiberdem_warnings INTERFACE -march=native)
  target_compile_definitions(fiberdem_warnings INTERFACE FIBERDEM_NATIVE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(lib)
add_subdirectory(geometry)
add_subdirectory(app)
add_subdirectory(bench)

add_executable(fiberdem app/main.cpp)
target_link_libraries(fiberdem PRIVATE fiberdem_app fiberdem_warnings)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
