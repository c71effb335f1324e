// curvature2d: exact solutions and invariants of plane curve shortening.
#include <doctest/doctest.h>

TEST_SUITE("curvature2d") {
  TEST_CASE("placeholder") { CHECK(true); }
}
