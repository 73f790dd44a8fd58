# A standalone consumer of an installed luxgrid: configure it with
#   cmake -S examples/embed -B build-sweep -DCMAKE_PREFIX_PATH=<luxgrid install prefix>
cmake_minimum_required(VERSION 3.20)
project(luxgrid_embed_example LANGUAGES CXX)

find_package(luxgrid 0.1 CONFIG REQUIRED)

add_executable(sweep sweep.cpp)
target_compile_features(sweep PRIVATE cxx_std_17)
target_compile_options(sweep PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(sweep PRIVATE luxgrid::luxgrid)
