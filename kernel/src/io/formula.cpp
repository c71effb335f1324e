#include "strand/io/formula.hpp"

#include <fmt/format.h>
#include <muParser.h>

#include <cmath>
#include <numbers>

#include "strand/error.hpp"
#include "strand/io/config.hpp"

namespace strand {

struct Formula::Impl {
  mu::Parser parser;
  double a = 0.0;
  std::string what;
};

Formula::Formula(const std::string& text, const std::string& what) : impl_(std::make_unique<Impl>()), text_(text) {
  impl_->what = what;
  try {
    impl_->parser.DefineVar("a", &impl_->a);
    impl_->parser.DefineConst("pi", std::numbers::pi);
    impl_->parser.SetExpr(text);
    impl_->parser.Eval();  // muparser reports syntax errors on first evaluation
  } catch (const mu::Parser::exception_type& e) {
    throw InputError(fmt::format("{}: malformed formula \"{}\": {}", what, shortened(text), shortened(e.GetMsg())));
  }
}

namespace {
std::string formula_text(const Config& config, const std::string& key) { return config.string(key); }
}  // namespace

Formula::Formula(const Config& config, const std::string& key)
    : Formula(formula_text(config, key), fmt::format("{}: {}", config.where(key), Config::shown(key))) {}

Formula::~Formula() = default;
Formula::Formula(Formula&&) noexcept = default;

double Formula::operator()(double a) const {
  impl_->a = a;
  double value = 0.0;
  try {
    value = impl_->parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw InputError(fmt::format("{}: formula \"{}\" fails at a = {:.17g}: {}", impl_->what, shortened(text_), a,
                                 shortened(e.GetMsg())));
  }
  // A curve or field from a formula that is not finite somewhere cannot start a run: say where.
  if (!std::isfinite(value))
    throw InputError(fmt::format("{}: formula \"{}\" is not finite at a = {:.17g} (it gives {})", impl_->what,
                                 shortened(text_), a,
                                 std::isnan(value) ? "NaN"
                                 : value > 0       ? "+inf"
                                                   : "-inf"));
  return value;
}

Eigen::ArrayXd Formula::operator()(const Eigen::ArrayXd& a) const {
  Eigen::ArrayXd out(a.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) out[i] = (*this)(a[i]);
  return out;
}

}  // namespace strand
