#pragma once
// The controller registry: one explicit, sorted table from a name to a factory and a parameter
// description (no self-registering statics, which vanish from static libraries and hide the
// list). The built-in table is written out in registry.cc; plugins add to a registry object at
// run time (controllers/plugin.h).

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "controllers/controller.h"
#include "controllers/parameters.h"
#include "plant/uvms_model.h"

namespace uvms {

/// What Create() throws when a factory (a law's constructor, a plugin's or Python's) throws:
/// the factory's message, after "the factory of 'NAME' threw: ". Not an InputError: the
/// parameters were resolved and checked before the factory ran, so this is the law failing,
/// and the trial loop records it as that law's failed trial while the campaign goes on.
class ControllerConstructionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One registered controller.
struct ControllerEntry {
  /// Builds the controller from a ResolveParameters() result (complete and in bounds).
  using Factory = std::function<std::unique_ptr<Controller>(
      const nlohmann::json& resolved, std::shared_ptr<const UvmsModel> nominal)>;

  std::string name;     ///< [a-z0-9_]+
  std::string summary;  ///< one line: the law
  std::vector<ParameterDescription> parameters;
  Factory factory;
};

/// An entry for controller class C with parameter aggregate P (P::Fields(), C(P, nominal)).
template <typename C, typename P>
ControllerEntry MakeControllerEntry(std::string name, std::string summary) {
  return {.name = std::move(name),
          .summary = std::move(summary),
          .parameters = DescribeParameters<P>(),
          .factory = [](const nlohmann::json& resolved,
                        std::shared_ptr<const UvmsModel> nominal) -> std::unique_ptr<Controller> {
            return std::make_unique<C>(ParametersFromResolved<P>(resolved), std::move(nominal));
          }};
}

class ControllerRegistry {
 public:
  /// An empty registry (a plugin's staging area; most callers want BuiltIn()).
  ControllerRegistry() = default;

  /// The seven built-in controllers: ctc, pid, smc_bl, smc_cr, smc_eal, smc_pr, smc_sta.
  static ControllerRegistry BuiltIn();

  /// Adds an entry, keeping the table sorted by name. Throws InputError for a duplicate or
  /// malformed name, a missing factory or inconsistent parameter descriptions.
  void Add(ControllerEntry entry);

  bool Contains(std::string_view name) const;
  /// Throws InputError "unknown controller 'x'; known: a, b, c".
  const ControllerEntry& Find(std::string_view name) const;
  /// Sorted.
  std::vector<std::string> Names() const;
  /// Sorted by name.
  std::span<const ControllerEntry> entries() const { return entries_; }

  /// `params` (an object or null) checked against `name`'s descriptions for a model whose DOFs
  /// are `dofs` and completed with the defaults, as Create() uses it: for echoing into result
  /// tables. `source` (default "controller 'name'") and `json_path` (where `params` sits in its
  /// file) prefix every InputError.
  nlohmann::json ResolveParameters(std::string_view name, const nlohmann::json& params,
                                   const DofVocabulary& dofs, const std::string& source = "",
                                   const std::string& json_path = "") const;

  /// A new controller `name` with `params` and the nominal model, whose DOFs size the per-DOF
  /// parameters. Throws InputError for an unknown name or bad parameters,
  /// std::invalid_argument for a null model (each before the factory runs), and
  /// ControllerConstructionError for anything the factory throws.
  std::unique_ptr<Controller> Create(std::string_view name, const nlohmann::json& params,
                                     std::shared_ptr<const UvmsModel> nominal,
                                     const std::string& source = "",
                                     const std::string& json_path = "") const;

 private:
  std::vector<ControllerEntry> entries_;
};

/// The tail of the refusal of an unknown controller name, after "expected one of: ...":
/// DidYouMean's suggestion when a known name is near, else the reminder that a plugin's law
/// exists only once its library is loaded.
std::string UnknownControllerHint(std::string_view name, std::span<const std::string_view> known);

/// The registry as `uvmsbench list --json` prints it: an array of
/// {name, summary, params: [{name, unit, default, lower, upper, per_dof, log_scale, tunable,
/// meaning}]}, sorted by name. "default" is a number when every DOF shares it, else an array
/// of num_dof = 6 + n: the defaults as they apply to a model with n joints.
nlohmann::json DescribeRegistry(const ControllerRegistry& registry, int num_dof);

/// The same for people: one block per controller, one line per parameter.
std::string DescribeRegistryText(const ControllerRegistry& registry, int num_dof);

}  // namespace uvms
