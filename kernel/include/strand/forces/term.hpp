// Physics that several models share, as terms a model composes (PyElastica's
// `sim.using(...)`): damping, body force, self-contact, filament interaction. Each term declares
// its own configuration keys, diagnostics and checkpoint state; a model lists the terms it
// supports (Forces::use) and the configuration switches each on. What a term computes (a force,
// a velocity, a damping rate) is its own typed call, which the model's right-hand side makes.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "strand/api.hpp"
#include "strand/io/checkpoint_codec.hpp"
#include "strand/io/config.hpp"
#include "strand/plugin/model.hpp"

namespace strand {

class STRAND_API ForceTerm {
 public:
  virtual ~ForceTerm();
  // The term's checkpoint section, and its name in messages.
  virtual std::string name() const = 0;
  // Its keys, each with type, default, meaning and range (ConfigSpec::add).
  virtual void declare(ConfigSpec& spec) const = 0;
  virtual void configure(const Config& config) = 0;
  // After configure: whether the configuration switched the term on (a model may skip work).
  virtual bool active() const = 0;
  // Its columns (DiagnosticTable::add); the term sets them in its own measure call.
  virtual void declare_diagnostics(DiagnosticTable& /*table*/) {}
  // State a restart needs to continue bit for bit, in the term's own section.
  virtual void save_state(CheckpointWriter& /*out*/) const {}
  virtual void load_state(CheckpointReader& /*in*/) {}
};

// The terms one model uses, in the order it uses them (their keys, columns and checkpoint
// sections come in that order).
class STRAND_API Forces {
 public:
  template <class Term, class... Args>
  Term& use(Args&&... args) {
    auto term = std::make_unique<Term>(std::forward<Args>(args)...);
    Term& added = *term;
    terms_.push_back(std::move(term));
    return added;
  }
  void declare(ConfigSpec& spec) const;
  void configure(const Config& config);
  void declare_diagnostics(DiagnosticTable& table);
  // Each term's state as a section named after it.
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);
  // Whether any term is active: a model without active terms has the conservative dynamics.
  bool any_active() const;

 private:
  std::vector<std::unique_ptr<ForceTerm>> terms_;
};

}  // namespace strand
