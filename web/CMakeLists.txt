# The viewer (docs/viewer.md, web/README.md): the page script web/src/viewer.js with three.js from
# npm, bundled by esbuild into one script, embedded in the library graspq_viewer (the page writer,
# web/cpp) that the graspq executable and the Python module link. The npm packages are installed
# into the build directory (npm ci from package-lock.json, offline when npm's cache has them) only
# when package-lock.json changes; the bundle is rebuilt when a source in web/src changes.
find_program(GRASPQ_NPM npm)
find_program(GRASPQ_NODE node)
if(GRASPQ_NPM AND GRASPQ_NODE)
  option(GRASPQ_BUILD_VIEWER "Bundle the viewer's page script (npm, esbuild) into graspq view" ON)
else()
  option(GRASPQ_BUILD_VIEWER "Bundle the viewer's page script (npm, esbuild) into graspq view" OFF)
endif()

set(web_source ${CMAKE_CURRENT_SOURCE_DIR})
set(web_binary ${CMAKE_CURRENT_BINARY_DIR})
set(GRASPQ_WEB_MODULES ${web_binary}/node_modules CACHE INTERNAL "the viewer's npm packages")

if(GRASPQ_BUILD_VIEWER)
  if(NOT GRASPQ_NPM OR NOT GRASPQ_NODE)
    message(FATAL_ERROR "GRASPQ_BUILD_VIEWER needs node and npm (Debian: nodejs npm; scripts/setup.sh installs them)")
  endif()
  file(READ ${web_source}/package-lock.json lock)
  string(JSON three_version GET "${lock}" packages node_modules/three version)
  set(GRASPQ_THREE_VERSION ${three_version} CACHE INTERNAL "three.js's version in the page")
  add_custom_command(
    OUTPUT ${web_binary}/node_modules/.graspq-installed
    COMMAND ${CMAKE_COMMAND} -E copy ${web_source}/package.json ${web_source}/package-lock.json ${web_binary}
    COMMAND ${GRASPQ_NPM} ci --prefer-offline --no-audit --no-fund --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${web_binary}/node_modules/.graspq-installed
    DEPENDS ${web_source}/package.json ${web_source}/package-lock.json
    WORKING_DIRECTORY ${web_binary}
    COMMENT "npm ci: three.js, esbuild, playwright-core (web/package-lock.json)"
    VERBATIM)
  file(GLOB web_scripts CONFIGURE_DEPENDS ${web_source}/src/*.js)
  add_custom_command(
    OUTPUT ${web_binary}/dist/viewer.js
    COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${web_binary}/node_modules
            ${web_binary}/node_modules/.bin/esbuild ${web_source}/src/viewer.js --bundle --minify --format=iife
            --target=es2020 --charset=ascii --legal-comments=eof --log-level=warning
            --define:GRASPQ_THREE_VERSION=\"${three_version}\" --outfile=${web_binary}/dist/viewer.js
    DEPENDS ${web_scripts} ${web_binary}/node_modules/.graspq-installed
    WORKING_DIRECTORY ${web_binary}
    COMMENT "esbuild: the viewer's page script with three.js ${three_version}"
    VERBATIM)
  add_custom_command(
    OUTPUT ${web_binary}/viewer_bundle.cpp
    COMMAND ${GRASPQ_NODE} ${web_source}/embed.mjs ${web_binary}/dist/viewer.js ${web_binary}/viewer_bundle.cpp
            ${three_version}
    DEPENDS ${web_binary}/dist/viewer.js ${web_source}/embed.mjs
    COMMENT "embedding the viewer's page script"
    VERBATIM)
  set(bundle_source ${web_binary}/viewer_bundle.cpp)
else()
  message(STATUS "graspq: the viewer is not built (no npm, or GRASPQ_BUILD_VIEWER OFF): graspq view will say so")
  set(bundle_source ${web_source}/cpp/no_bundle.cpp)
endif()

add_library(graspq_viewer STATIC ${web_source}/cpp/view_page.cpp ${bundle_source})
target_include_directories(graspq_viewer PUBLIC ${web_source}/cpp)
target_link_libraries(graspq_viewer PUBLIC graspq::graspq nlohmann_json::nlohmann_json)
target_compile_definitions(graspq_viewer PRIVATE GRASPQ_VIEW_VERSION="${PROJECT_VERSION}")
set_target_properties(graspq_viewer PROPERTIES POSITION_INDEPENDENT_CODE ON)  # the Python module links it

# The Python module's graspq._graspq._view_page (python/src/view_bindings.cpp) writes the same page.
if(TARGET graspq_python)
  target_link_libraries(graspq_python PRIVATE graspq_viewer)
endif()

# tests/apps/view_page_test.cpp calls the page writer directly.
if(TARGET graspq_tests)
  target_link_libraries(graspq_tests PRIVATE graspq_viewer)
endif()

# The page in a real browser (tests/viewer/view_browser_test.cjs): Debian's chromium, headless,
# driven by playwright-core from the npm packages above. It fails when /usr/bin/chromium is missing
# (scripts/setup.sh installs it). The page and a screenshot are kept in ${web_binary}/browser-test.
if(GRASPQ_BUILD_TESTS AND GRASPQ_BUILD_VIEWER AND TARGET graspq_cli)
  add_test(NAME viewer_browser
    COMMAND ${GRASPQ_NODE} ${PROJECT_SOURCE_DIR}/tests/viewer/view_browser_test.cjs
            --graspq $<TARGET_FILE:graspq_cli> --source ${PROJECT_SOURCE_DIR} --out ${web_binary}/browser-test)
  set_tests_properties(viewer_browser PROPERTIES TIMEOUT 300 ENVIRONMENT "NODE_PATH=${web_binary}/node_modules")
endif()
