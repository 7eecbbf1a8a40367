# Module libraries, in dependency order: core <- topopt <- mechanism; core <- slicer, furniture, shelf.
fabsynth_module(core polyclipping nlohmann_json::nlohmann_json TBB::tbb ZLIB::ZLIB Threads::Threads)
include(cmake/slicer.cmake OPTIONAL)
include(cmake/topopt.cmake OPTIONAL)
include(cmake/mechanism.cmake OPTIONAL)
include(cmake/furniture.cmake OPTIONAL)
include(cmake/shelf.cmake OPTIONAL)
include(cmake/server.cmake OPTIONAL)

# The command line: src/cli links every module that exists.
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(fabsynth ${cli_srcs})
target_include_directories(fabsynth PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(fabsynth PRIVATE FABSYNTH_VERSION="${PROJECT_VERSION}")
target_link_libraries(fabsynth PRIVATE fabsynth_core)
foreach(m slicer topopt mechanism furniture shelf server)
  if(TARGET fabsynth_${m})
    target_link_libraries(fabsynth PRIVATE fabsynth_${m})
    target_compile_definitions(fabsynth PRIVATE FABSYNTH_HAVE_${m})
  endif()
endforeach()

fabsynth_tests(core fabsynth_core)
foreach(m slicer topopt mechanism furniture shelf server)
  if(TARGET fabsynth_${m})
    fabsynth_tests(${m} fabsynth_${m})
  endif()
endforeach()
add_subdirectory(tests/fuzz)
if(benchmark_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# The set-up scripts on machines simulated by stubs (a fresh one, a complete one, no root, ...).
add_test(NAME setup.install_deps COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/setup/install_deps_test.sh
  ${CMAKE_CURRENT_SOURCE_DIR} install)
add_test(NAME setup.web_deps COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/setup/install_deps_test.sh
  ${CMAKE_CURRENT_SOURCE_DIR} web)
set_tests_properties(setup.install_deps setup.web_deps PROPERTIES TIMEOUT 60)

# The browser tests of the web app (tests/web/run.mjs: real Chromium through every tab, layout
# screenshots at 390 and 1440 px into build/web/); skipped when node, chromium, playwright-core
# or three.js (scripts/web-deps.sh --tests) is missing.
if(TARGET fabsynth_server)
  add_test(NAME web.browser COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/web/ctest.sh
    $<TARGET_FILE:fabsynth> ${CMAKE_CURRENT_BINARY_DIR}/web)
  set_tests_properties(web.browser PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()
