// Formulas of the parameter `a` from the config (muparser), e.g. "cos(2*pi*a)".
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "strand/api.hpp"

namespace strand {

class Config;

class STRAND_API Formula {
 public:
  // Parses the formula text of a config key; a malformed formula is an InputError naming the
  // key, the file and line, and muparser's message.
  Formula(const Config& config, const std::string& key);
  Formula(const std::string& text, const std::string& what);
  ~Formula();
  Formula(Formula&&) noexcept;

  // The value at a; a value that is not finite (or a failed evaluation) is an InputError naming
  // the key, the formula and a.
  double operator()(double a) const;
  Eigen::ArrayXd operator()(const Eigen::ArrayXd& a) const;
  const std::string& text() const { return text_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string text_;
};

}  // namespace strand
