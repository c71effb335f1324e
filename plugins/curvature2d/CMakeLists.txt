strand_add_model(curvature2d SOURCES model.cpp TESTS test_curvature2d.cpp)
