# kirchhoff: the twisted elastic rod with damping and self-contact (paper Sec. 4, 6.3, 7.5).
strand_add_model(kirchhoff SOURCES model.cpp intrinsic.cpp cartesian.cpp TESTS test_kirchhoff.cpp test_cartesian.cpp)
