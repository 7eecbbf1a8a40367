# Furniture (thesis 2.2): parametric flat-pack designs, docking, MinWastage, cutting plans; nest.
find_package(muparser REQUIRED)
fabsynth_module(furniture fabsynth_core muparser::muparser Eigen3::Eigen)

# `fabsynth nest` on the 40-part laser project (fast, repeatable) and on bad drawings.
add_test(NAME furniture.laser_project COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/furniture/laser_project_test.sh
  $<TARGET_FILE:fabsynth> ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(furniture.laser_project PROPERTIES TIMEOUT 300)
