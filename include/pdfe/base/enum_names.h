#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pdfe
{
  /**
   * The one way pdfe maps an enum to its scene text and back: each enum that
   * is not a registered model (see registry.h) specialises enum_table()
   * next to its declaration, in declaration order.
   */
  template <typename Enum>
  const std::vector<std::pair<Enum, const char *>> &
  enum_table();

  /// The scene text of @p value.
  template <typename Enum>
  std::string
  enum_name(const Enum value)
  {
    for (const auto &[e, text] : enum_table<Enum>())
      if (e == value)
        return text;
    throw std::logic_error("enum_name: a value without a name");
  }

  /// The value named @p text (an entry checked by its Patterns::Selection).
  template <typename Enum>
  Enum
  enum_value(const std::string &text)
  {
    for (const auto &[e, t] : enum_table<Enum>())
      if (text == t)
        return e;
    throw std::logic_error("enum_value: '" + text + "' names no value");
  }

  /// "a|b|c", for Patterns::Selection.
  template <typename Enum>
  std::string
  enum_names()
  {
    std::string s;
    for (const auto &[e, t] : enum_table<Enum>())
      s += (s.empty() ? "" : "|") + std::string(t);
    return s;
  }
} // namespace pdfe

/// Specialises pdfe::enum_table for @p Enum, at global scope: PDFE_ENUM_NAMES(Kind, {Kind::a, "a"}, {Kind::b, "b"})
#define PDFE_ENUM_NAMES(Enum, ...)                                                  \
  template <>                                                                       \
  inline const std::vector<std::pair<Enum, const char *>> &pdfe::enum_table<Enum>() \
  {                                                                                 \
    static const std::vector<std::pair<Enum, const char *>> table{__VA_ARGS__};     \
    return table;                                                                   \
  }
