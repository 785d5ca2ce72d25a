# An element model built outside the drillsim tree, against an installed drillsim (README.md):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<drillsim prefix> && cmake --build build
#   DRILLSIM_PLUGIN_PATH=build/plugins <prefix>/bin/drillsim run cable_mass.toml
# drillsim_add_plugin (from find_package(drillsim)) names the library cable_mass.drillsim.so, links drillsim::sdk
# and drillsim::numerics, and hides every symbol but the plugin's three exported ones.
cmake_minimum_required(VERSION 3.25)
project(third_party_model LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)

find_package(drillsim 0.1 REQUIRED)
drillsim_add_plugin(cable_mass SOURCES cable_mass.cpp OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/plugins")
target_compile_options(cable_mass PRIVATE -Wall -Wextra -Werror)
