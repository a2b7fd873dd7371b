# An outside project using the installed descry package (find_package + descry::descry).
cmake_minimum_required(VERSION 3.25)
project(descry_consumer LANGUAGES CXX)
find_package(descry CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE descry::descry)
