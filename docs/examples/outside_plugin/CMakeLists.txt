# An outside plugin project: everything it needs comes from an installed kron.
cmake_minimum_required(VERSION 3.22)
project(acme_plugins LANGUAGES CXX)

find_package(kron 1 REQUIRED)   # any kron speaking plugin ABI 1.x
kron_add_plugin(acme_load_freqdep SOURCES freqdep_load.cc)
