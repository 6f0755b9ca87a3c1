# tetherplan::viewer — the self-contained 3-D page of a plan, its scene and its flights
# (docs/viewer.md), and the readers of the flight files it is made from.  The page's script,
# template and style (web/) and three.js (third_party/three/, pinned by web/package-lock.json)
# are embedded in the library at build time.
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(three ${PROJECT_SOURCE_DIR}/third_party/three)
set(assets ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp)
set(asset_files ${web}/page.html ${web}/viewer.css ${web}/viewer.js
  ${three}/three.core.min.js ${three}/three.module.min.js ${three}/OrbitControls.js ${three}/VERSION)
# three.module.min.js imports its core by a relative path, which a data: URL cannot resolve;
# the page's import map names the core "three/core" instead.
add_custom_command(OUTPUT ${assets}
  COMMAND ${CMAKE_COMMAND} -DOUT=${assets} -DNAMESPACE=tetherplan::viewer::assets
    "-DITEMS=kPageHtml=${web}/page.html|kViewerCss=${web}/viewer.css|kViewerJs=${web}/viewer.js|kThreeCore=${three}/three.core.min.js|kThreeModule=${three}/three.module.min.js|kOrbitControls=${three}/OrbitControls.js|kThreeVersion=${three}/VERSION"
    -DREPLACE_IN=kThreeModule "-DREPLACE_FROM=\"./three.core.min.js\"" "-DREPLACE_TO=\"three/core\""
    -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${asset_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the view page and three.js" VERBATIM)
tetherplan_add_module(viewer SOURCES
  src/view_page.cpp
  src/svg_figures.cpp
  src/flight_files.cpp
  ${assets})
target_link_libraries(tetherplan_viewer PUBLIC tetherplan_planner PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(tetherplan_viewer PRIVATE ${PROJECT_BINARY_DIR}/include)  # version.hpp
