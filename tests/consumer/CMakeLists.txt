# An embedding project built against the installed package: install binpick into a
# temporary prefix, configure tests/consumer/project with find_package(binpick), build
# it and run it. Proves the exported targets, the installed headers and data.
# A sanitizer build's library needs the sanitizer runtime in the program too.
set(_consumer_flags "")
if(BINPICK_SANITIZE)
  set(_consumer_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
elseif(BINPICK_TSAN)
  set(_consumer_flags "-fsanitize=thread -fno-omit-frame-pointer")
endif()
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_COMMAND}
    -DBINPICK_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${_consumer_flags}"
    -DEMBEDDING_EXAMPLE=${PROJECT_SOURCE_DIR}/tests/planning/embedding_example.cpp
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(consumer.find_package PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "consumer: ok")
