#pragma once

#include <string>
#include <utility>
#include <vector>

namespace pdfe::io
{
  /**
   * A flat JSON object whose keys keep their insertion order; numbers with
   * full double precision, non-finite numbers as null.
   */
  class JsonObject
  {
  public:
    /// Sets @p key to a number.
    void
    set(const std::string &key, double value);
    /// Sets @p key to an integer.
    void
    set(const std::string &key, long value);
    /// Sets @p key to an unsigned integer.
    void
    set(const std::string &key, unsigned long value);
    /// Sets @p key to an unsigned integer.
    void
    set(const std::string &key, unsigned int value)
    {
      set(key, static_cast<unsigned long>(value));
    }
    /// Sets @p key to an integer.
    void
    set(const std::string &key, int value)
    {
      set(key, static_cast<long>(value));
    }
    /// Sets @p key to true or false.
    void
    set(const std::string &key, bool value);
    /// Sets @p key to a string.
    void
    set(const std::string &key, const std::string &value);
    /// Sets @p key to a string.
    void
    set(const std::string &key, const char *value)
    {
      set(key, std::string(value));
    }
    /// Sets @p key to an array of numbers.
    void
    set(const std::string &key, const std::vector<double> &values);

    /// The object, one key per line.
    std::string
    str() const;

  private:
    void
                                                     set_raw(const std::string &key, const std::string &json);
    std::vector<std::pair<std::string, std::string>> entries;
  };

  /// @p text as a JSON string literal.
  std::string
  json_string(const std::string &text);
} // namespace pdfe::io
