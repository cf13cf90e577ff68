# An outside plugin project: everything it needs comes from an installed kron.
cmake_minimum_required(VERSION 3.22)
project(acme_plugins LANGUAGES CXX)

find_package(kron 1 REQUIRED)   # any kron speaking plugin ABI 1.x
kron_add_plugin(acme_load_freqdep SOURCES freqdep_load.cc)

# The author's own test, with kron's test kit (kron/sdk/testkit.h).
enable_testing()
add_executable(freqdep_load_test freqdep_load_test.cc freqdep_load.cc)
target_link_libraries(freqdep_load_test PRIVATE kron::sdk)
add_test(NAME freqdep_load_test COMMAND freqdep_load_test)

# And kron's own check of its Jacobian, with the installed program (KRON_EXECUTABLE, or
# the imported target kron::kron).
add_test(NAME freqdep_load_kron_check
         COMMAND ${KRON_EXECUTABLE} --plugin $<TARGET_FILE:acme_load_freqdep>
                 plugins check acme.load.freqdep)

# A differential test in a whole study (kron/engine/testkit.h, GoogleTest): the outside
# model through the real loader against the built-in model it must equal.
find_package(GTest REQUIRED)
add_executable(freqdep_load_study_test freqdep_load_study_test.cc)
target_link_libraries(freqdep_load_study_test PRIVATE kron::engine GTest::gtest_main)
target_compile_definitions(freqdep_load_study_test PRIVATE
  ACME_PLUGIN="$<TARGET_FILE:acme_load_freqdep>")
add_dependencies(freqdep_load_study_test acme_load_freqdep)
include(GoogleTest)
gtest_discover_tests(freqdep_load_study_test)
