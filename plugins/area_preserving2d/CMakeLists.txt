strand_add_model(area_preserving2d SOURCES model.cpp TESTS test_area_preserving2d.cpp)
