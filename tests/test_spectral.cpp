// Spectral grid operations against closed forms.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "strand/spectral/grid.hpp"

using strand::Field;
using strand::SpectralGrid;
constexpr double pi = std::numbers::pi;

TEST_SUITE("spectral") {
  TEST_CASE("derivatives of a smooth periodic function match the closed form to round-off") {
    for (double period : {1.0, 2.0 * pi, 3.5}) {
      CAPTURE(period);
      const SpectralGrid g(64, period);
      const Field a = g.nodes();
      const double w = 2.0 * pi / period;
      // f = exp(sin(w a)): analytic, every Fourier mode present.
      const Field f = (w * a).sin().exp();
      const Field f1 = w * (w * a).cos() * f;
      const Field f2 = w * w * ((w * a).cos().square() - (w * a).sin()) * f;
      CHECK((g.derivative(f, 1) - f1).abs().maxCoeff() < 1e-11 * w);
      CHECK((g.derivative(f, 2) - f2).abs().maxCoeff() < 1e-10 * w * w);
    }
  }

  TEST_CASE("wisdom measured for a grid's transforms serves the grids made after it, which stay exact") {
    // Whether this FFTW took the compiled wisdom depends on its version and configuration (the
    // plans are then FFTW_ESTIMATE's); bench_fft reports it with the plans' speed.
    MESSAGE("compiled wisdom accepted: " << SpectralGrid::compiled_wisdom_accepted());
    const std::string wisdom = SpectralGrid::measure_wisdom({32});
    CHECK(wisdom.rfind("(fftw-3", 0) == 0);
    CHECK(wisdom.find("codelet") != std::string::npos);  // plans, not an empty header
    const SpectralGrid g(32, 2.0 * pi);
    const Field a = g.nodes();
    CHECK((g.derivative(a.sin().exp()) - a.cos() * a.sin().exp()).abs().maxCoeff() < 1e-12);
    CHECK_THROWS_AS(SpectralGrid::measure_wisdom({32, 7}), std::invalid_argument);  // before forgetting any
  }

  TEST_CASE("the first derivative gives the bits of forward, differentiate and inverse") {
    const SpectralGrid g(64, 3.5);
    const Field a = g.nodes();
    // Every mode present, the Nyquist mode included (cos(pi j) = +-1 at the nodes).
    const Field f = (2.0 * pi * a / 3.5).sin().exp() + 0.3 * (pi * Field::LinSpaced(64, 0, 63)).cos();
    Eigen::ArrayXcd fhat = g.forward(f);
    g.differentiate(fhat, 1);
    CHECK((g.derivative(f) == g.inverse(fhat)).all());
  }

  TEST_CASE("apply_symbol gives the bits of inverse(forward(f) * symbol), in place too") {
    const SpectralGrid g(64, 3.5);
    Field f = (2.0 * pi * g.nodes() / 3.5).sin().exp() + 0.3 * (pi * Field::LinSpaced(64, 0, 63)).cos();
    const Field symbol = 1.0 / (1.0 + Field::LinSpaced(g.modes(), 0, g.modes() - 1).square());
    const Field expected = g.inverse(g.forward(f) * symbol);
    Field out(64);
    g.apply_symbol(f, symbol, out);
    CHECK((out == expected).all());
    g.apply_symbol(f, symbol, f);
    CHECK((f == expected).all());
  }

  TEST_CASE("two first derivatives at once agree with one at a time, the Nyquist mode dropped from both") {
    for (double period : {1.0, 2.0 * pi, 3.5}) {
      CAPTURE(period);
      const SpectralGrid g(64, period);
      const Field a = g.nodes(), alternating = (pi * Field::LinSpaced(64, 0, 63)).cos();
      const double w = 2.0 * pi / period;
      const Field f = (w * a).sin().exp() + 0.3 * alternating,
                  h = (2.0 * w * a).cos() / (1.5 + (w * a).sin()) - alternating;
      Field df(64), dh(64);
      g.derivatives(f, h, df, dh);
      CHECK((df - g.derivative(f)).abs().maxCoeff() < 1e-12 * w);
      CHECK((dh - g.derivative(h)).abs().maxCoeff() < 1e-12 * w);
      // Against the closed form of the smooth parts (the alternating parts' derivative is dropped).
      CHECK((df - w * (w * a).cos() * (w * a).sin().exp()).abs().maxCoeff() < 1e-11 * w);
    }
  }

  TEST_CASE("Hilbert transform maps cos to sin and sin to -cos (symbol -i sgn k)") {
    const SpectralGrid g(32, 2.0 * pi);
    const Field a = g.nodes();
    CHECK((g.hilbert((3.0 * a).cos()) - (3.0 * a).sin()).abs().maxCoeff() < 1e-14);
    CHECK((g.hilbert((5.0 * a).sin()) + (5.0 * a).cos()).abs().maxCoeff() < 1e-14);
    CHECK(g.hilbert(Field::Constant(32, 2.0)).abs().maxCoeff() < 1e-15);
  }

  TEST_CASE("antiderivative removes the mean and vanishes at zero; integral keeps the linear part") {
    const SpectralGrid g(64, 1.0);
    const Field a = g.nodes();
    const Field f = 0.7 + (2.0 * pi * a).cos();
    const Field anti = (2.0 * pi * a).sin() / (2.0 * pi);
    CHECK((g.antiderivative(f) - anti).abs().maxCoeff() < 1e-15);
    CHECK((g.integral(f) - (0.7 * a + anti)).abs().maxCoeff() < 1e-14);
  }

  TEST_CASE("trigonometric interpolation reproduces the function between nodes") {
    const SpectralGrid g(64, 2.0 * pi);
    const Field f = g.nodes().sin().exp();
    const auto fhat = g.forward(f);
    for (double x : {0.1234, 1.0, 2.5, 6.2}) {
      CAPTURE(x);
      CHECK(g.interpolate(fhat, x) == doctest::Approx(std::exp(std::sin(x))).epsilon(1e-13));
      CHECK(g.interpolate_derivative(fhat, x) == doctest::Approx(std::cos(x) * std::exp(std::sin(x))).epsilon(1e-12));
    }
  }

  TEST_CASE("forward then inverse is the identity; coefficients are normalised") {
    const SpectralGrid g(16, 1.0);
    const Field a = g.nodes();
    const Field f = 2.0 + 3.0 * (2.0 * pi * 2.0 * a).cos();
    const auto fhat = g.forward(f);
    CHECK(fhat[0].real() == doctest::Approx(2.0));
    CHECK(fhat[2].real() == doctest::Approx(1.5));  // cos = (e^{ix} + e^{-ix}) / 2
    CHECK((g.inverse(fhat) - f).abs().maxCoeff() < 1e-14);
  }

  TEST_CASE("filters: exponential damps only the top modes; krasny zeroes tiny modes") {
    const int n = 256;
    strand::Spectrum s = strand::Spectrum::Ones(n / 2 + 1);
    strand::Filter exp_filter{strand::FilterKind::exponential};
    exp_filter.apply(s, n);
    CHECK(std::abs(s[n / 4]) == doctest::Approx(1.0).epsilon(1e-6));  // 2|k|/N = 0.5: untouched
    CHECK(std::abs(s[n / 2]) == doctest::Approx(std::exp(-10.0)));    // at Nyquist exp(-10)
    strand::Spectrum t = strand::Spectrum::Constant(8, 1e-15);
    t[3] = 1.0;
    strand::Filter krasny{strand::FilterKind::krasny};
    krasny.apply(t, 14);
    CHECK(std::abs(t[0]) == doctest::Approx(1e-15));  // the mean is never touched
    CHECK(std::abs(t[1]) == 0.0);
    CHECK(std::abs(t[3]) == 1.0);
  }

  TEST_CASE("tail fraction is small for a resolved field and large for grid-scale noise") {
    const SpectralGrid g(64, 1.0);
    const Field smooth = (2.0 * pi * g.nodes()).sin().exp();
    Field noise = smooth;
    for (int j = 0; j < 64; ++j) noise[j] += (j % 2 ? 0.5 : -0.5);
    CHECK(strand::tail_fraction(g.forward(smooth)) < 1e-10);
    CHECK(strand::tail_fraction(g.forward(noise)) > 0.2);
  }
}
