# Furniture (thesis 2.2): parametric flat-pack designs, docking, MinWastage, cutting plans; nest.
find_package(muparser REQUIRED)
fabsynth_module(furniture fabsynth_core muparser::muparser Eigen3::Eigen)
