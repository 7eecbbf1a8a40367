fabsynth_module(shelf fabsynth_core Eigen3::Eigen)
