#pragma once

#include <pdfe/base/exceptions.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pdfe
{
  /**
   * The named models of one kind: micromoduli, stiffness corrections,
   * quasi-static solvers, load protocols, postprocessors. A model registers
   * itself in one line of its own .cc file with PDFE_REGISTER, so adding one
   * touches that file and nothing else; the names feed
   * `Patterns::Selection` and the descriptions the help of
   * `--print-parameters` (as ASPECT's plugin registries do).
   *
   * @tparam Interface the base class of the models
   * @tparam Arguments what a model's constructor takes
   */
  template <typename Interface, typename... Arguments>
  class Registry
  {
  public:
    /// Makes a model from the registry's arguments.
    using Factory = std::function<std::unique_ptr<Interface>(Arguments...)>;

    /// One registered model.
    struct Entry
    {
      std::string name;        ///< the name a scene gives
      std::string description; ///< one line for the help text
      Factory     create;      ///< makes the model
    };

    /// Adds a model; returns true (for the registering static).
    static bool
    add(const std::string &name, const std::string &description, Factory create)
    {
      auto &e = storage();
      if (std::any_of(e.begin(), e.end(), [&](const Entry &x) { return x.name == name; }))
        throw std::logic_error("Registry: '" + name + "' registered twice");
      e.push_back({name, description, std::move(create)});
      // the order of static initialisation is unspecified: keep a fixed one
      std::sort(e.begin(), e.end(), [](const Entry &a, const Entry &b) { return a.name < b.name; });
      return true;
    }

    /// The registered models, sorted by name.
    static const std::vector<Entry> &
    entries()
    {
      return storage();
    }

    /// "a|b|c", for Patterns::Selection.
    static std::string
    names()
    {
      std::string s;
      for (const auto &e : storage())
        s += (s.empty() ? "" : "|") + e.name;
      return s;
    }

    /// "a: what a is; b: what b is", for the help text of an entry.
    static std::string
    descriptions()
    {
      std::string s;
      for (const auto &e : storage())
        s += (s.empty() ? "" : "; ") + e.name + " = " + e.description;
      return s;
    }

    /// Whether a model is registered under @p name.
    static bool
    has(const std::string &name)
    {
      const auto &e = storage();
      return std::any_of(e.begin(), e.end(), [&](const Entry &x) { return x.name == name; });
    }

    /// The model @p name; InputError naming the known ones when there is none.
    static std::unique_ptr<Interface>
    create(const std::string &name, Arguments... arguments)
    {
      for (const auto &e : storage())
        if (e.name == name)
          return e.create(std::forward<Arguments>(arguments)...);
      throw InputError("unknown model '" + name + "' (known: " + names() + ")");
    }

  private:
    /// The entries; not inline, so that a registry the library instantiates is the library's.
    static std::vector<Entry> &
    storage();
  };

  template <typename Interface, typename... Arguments>
  std::vector<typename Registry<Interface, Arguments...>::Entry> &
  Registry<Interface, Arguments...>::storage()
  {
    static std::vector<Entry> e; // constructed on first use: safe from any static initialiser
    return e;
  }
} // namespace pdfe

/**
 * Declares that the library instantiates the registry type given (with
 * PDFE_INSTANTIATE_REGISTRY in one .cc): one registry in every program that
 * links pdfe, which loads the library and with it the models it registers.
 */
#define PDFE_DECLARE_REGISTRY(...) extern template class __VA_ARGS__;
/// Instantiates the registry type given (see PDFE_DECLARE_REGISTRY), at global scope.
#define PDFE_INSTANTIATE_REGISTRY(...) template class __VA_ARGS__;

#define PDFE_REGISTRY_CONCAT_(a, b) a##b
#define PDFE_REGISTRY_CONCAT(a, b) PDFE_REGISTRY_CONCAT_(a, b)

/**
 * Registers @p Class under @p name in @p RegistryType (a pdfe::Registry):
 * one line in the model's own .cc file, at namespace scope. The class is
 * constructed from the registry's arguments.
 */
#define PDFE_REGISTER(RegistryType, Class, name, description)                                                        \
  namespace                                                                                                          \
  {                                                                                                                  \
    [[maybe_unused]] const bool PDFE_REGISTRY_CONCAT(pdfe_registered_, __LINE__) = RegistryType::add(                \
      name, description,                                                                                             \
      [](auto &&...arguments) { return std::make_unique<Class>(std::forward<decltype(arguments)>(arguments)...); }); \
  }
