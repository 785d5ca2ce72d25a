# A friction law built outside the drillsim tree, against an installed drillsim:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<drillsim prefix> && cmake --build build
# then point a study's [plugins] paths at build/plugins. drillsim_add_plugin names the library
# stribeck_friction.drillsim.so: drillsim opens only files named *.drillsim.so in a plugin folder.
cmake_minimum_required(VERSION 3.25)
project(third_party_friction LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)

find_package(drillsim 0.1 REQUIRED)
drillsim_add_plugin(stribeck_friction SOURCES stribeck_friction.cpp
                    OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/plugins")
