# Examples that use rendezvous as an installed package:
#   cmake --install build --prefix /opt/rendezvous
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/opt/rendezvous
#   cmake --build build-examples && build-examples/circle_team out/circle_team
# (the suite does exactly this: test packaging_example_circle_team).
cmake_minimum_required(VERSION 3.22)
project(rendezvous_examples LANGUAGES CXX)

find_package(rendezvous 0.1 REQUIRED)

add_executable(circle_team circle_team.cpp)
# rendezvous::io: scenarios and run outputs (yaml-cpp, nlohmann_json come with it).
target_link_libraries(circle_team PRIVATE rendezvous::io)
