#include "strand/forces/term.hpp"

#include <algorithm>

namespace strand {

ForceTerm::~ForceTerm() = default;

void Forces::declare(ConfigSpec& spec) const {
  for (const auto& term : terms_) term->declare(spec);
}

void Forces::configure(const Config& config) {
  for (const auto& term : terms_) term->configure(config);
}

void Forces::declare_diagnostics(DiagnosticTable& table) {
  for (const auto& term : terms_) term->declare_diagnostics(table);
}

void Forces::save_state(CheckpointWriter& out) const {
  for (const auto& term : terms_) {
    CheckpointWriter section;
    term->save_state(section);
    out.put_section(term->name(), section.records());
  }
}

void Forces::load_state(CheckpointReader& in) {
  for (const auto& term : terms_) {
    CheckpointReader section = in.section(term->name());
    term->load_state(section);
    section.finish();
  }
}

bool Forces::any_active() const {
  return std::any_of(terms_.begin(), terms_.end(), [](const auto& term) { return term->active(); });
}

}  // namespace strand
