# A program built on an installed regolith, as a user's project would be: it finds the package,
# links the library target and uses the public headers only.
cmake_minimum_required(VERSION 3.18)
project(regolith_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(regolith CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE regolith::regolith)
