# Mechanism pipeline (thesis 2.1). Box2D lives in simulation.cpp, Gecode in depth_csp.cpp and CGAL
# in triangulate.cpp only; Eigen in joint_projection.cpp.
fabsynth_module(mechanism fabsynth_core fabsynth_topopt box2d Eigen3::Eigen gecodesearch gecodeminimodel gecodeint gecodekernel gecodesupport gmp mpfr)
