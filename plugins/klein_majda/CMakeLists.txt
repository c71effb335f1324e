# klein_majda: interacting vortex filaments (paper Sec. 5, 7.6).
strand_add_model(klein_majda SOURCES model.cpp formulations.cpp TESTS test_klein_majda.cpp)
