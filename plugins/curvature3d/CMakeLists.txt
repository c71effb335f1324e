strand_add_model(curvature3d SOURCES model.cpp TESTS test_curvature3d.cpp)
