#include <pdfe/io/json.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace pdfe::io
{
  namespace
  {
    std::string
    number(const double value)
    {
      if (!std::isfinite(value))
        return "null";
      char buffer[32];
      std::snprintf(buffer, sizeof(buffer), "%.17g", value);
      return buffer;
    }
  } // namespace

  std::string
  json_string(const std::string &text)
  {
    std::string out = "\"";
    for (const char c : text)
      switch (c)
        {
          case '"':
            out += "\\\"";
            break;
          case '\\':
            out += "\\\\";
            break;
          case '\n':
            out += "\\n";
            break;
          case '\t':
            out += "\\t";
            break;
          default:
            if (static_cast<unsigned char>(c) < 0x20)
              {
                char buffer[8];
                std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
                out += buffer;
              }
            else
              out += c;
        }
    return out + "\"";
  }

  void
  JsonObject::set_raw(const std::string &key, const std::string &json)
  {
    for (auto &entry : entries)
      if (entry.first == key)
        {
          entry.second = json;
          return;
        }
    entries.emplace_back(key, json);
  }

  void
  JsonObject::set(const std::string &key, const double value)
  {
    set_raw(key, number(value));
  }
  void
  JsonObject::set(const std::string &key, const long value)
  {
    set_raw(key, std::to_string(value));
  }
  void
  JsonObject::set(const std::string &key, const unsigned long value)
  {
    set_raw(key, std::to_string(value));
  }
  void
  JsonObject::set(const std::string &key, const bool value)
  {
    set_raw(key, value ? "true" : "false");
  }
  void
  JsonObject::set(const std::string &key, const std::string &value)
  {
    set_raw(key, json_string(value));
  }
  void
  JsonObject::set(const std::string &key, const std::vector<double> &values)
  {
    std::string json = "[";
    for (std::size_t i = 0; i < values.size(); ++i)
      json += (i ? ", " : "") + number(values[i]);
    set_raw(key, json + "]");
  }

  std::string
  JsonObject::str() const
  {
    std::ostringstream out;
    out << "{\n";
    for (std::size_t i = 0; i < entries.size(); ++i)
      out << "  " << json_string(entries[i].first) << ": " << entries[i].second
          << (i + 1 < entries.size() ? ",\n" : "\n");
    out << "}\n";
    return out.str();
  }
} // namespace pdfe::io
