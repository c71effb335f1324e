// Exception types that cross the plugin boundary (default visibility, so a throw in a plugin
// is caught in the runner under -fvisibility=hidden). Each maps to one runner exit code. Their
// destructors are defined in the kernel, which makes it the one home of their vtables: an
// exception thrown by a plugin stays valid after the plugin is unloaded while it propagates.
#pragma once

#include <stdexcept>
#include <string>

#include "strand/api.hpp"

namespace strand {

// Bad input from the user: a config key, a formula, a command-line value. Exit code 2.
class STRAND_API InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
  ~InputError() override;
};

// A plugin could not be found or loaded. Exit code 4.
class STRAND_API PluginError : public std::runtime_error {
 public:
  explicit PluginError(const std::string& what) : std::runtime_error(what) {}
  ~PluginError() override;
};

// A kernel solver that did not converge (e.g. the periodic variable-coefficient solve): not a
// numerical blow-up of the run but a failure of the method on this input. Exit code 5.
class STRAND_API SolverError : public std::runtime_error {
 public:
  explicit SolverError(const std::string& what) : std::runtime_error(what) {}
  ~SolverError() override;
};

// Non-finite values met inside a right-hand side (a stage of a step that blew up, seen by a
// force such as the self-contact before the state is checked): a numerical blow-up. Exit code 3.
class STRAND_API NonFiniteError : public std::runtime_error {
 public:
  explicit NonFiniteError(const std::string& what) : std::runtime_error(what) {}
  ~NonFiniteError() override;
};

// A stop requested (SIGINT, SIGTERM) during a long set-up, e.g. the equal-arclength
// reparametrisation of a curve at large N: the run ends with exit 130 and nothing written.
class STRAND_API Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& what) : std::runtime_error(what) {}
  ~Interrupted() override;
};

// The set-up's stop request: `check` (async-signal-safe state, e.g. a flag a signal handler
// sets) is polled by check_interrupt(), which long set-up loops call; it throws Interrupted when
// check() is true. No check (the default, or nullptr) never interrupts.
STRAND_API void set_interrupt_check(bool (*check)());
STRAND_API void check_interrupt();

}  // namespace strand
