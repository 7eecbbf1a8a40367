# topopt: 2D SIMP topology optimisation (Q4 plane stress, CHOLMOD, Eigen fallback).
fabsynth_module(topopt fabsynth_core cholmod gomp)
target_link_libraries(fabsynth_topopt PRIVATE Eigen3::Eigen)
target_include_directories(fabsynth_topopt PRIVATE /usr/include/suitesparse)
