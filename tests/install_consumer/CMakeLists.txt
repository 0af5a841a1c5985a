# A project outside omnipara's tree that uses an installed omnipara, as a C++ user would:
#   cmake -S tests/install_consumer -B <dir> -DCMAKE_PREFIX_PATH=<install prefix>
# scripts/test_install.sh builds and runs it against a fresh install.
cmake_minimum_required(VERSION 3.16)
project(omnipara_consumer LANGUAGES CXX)

find_package(omnipara 0.1 REQUIRED)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE omnipara::omnipara)
