// Command lines of the benchmark programs that take "--name value" pairs (vfray-demo,
// vfray-mappers): each name's handler is the caller's.
#pragma once

#include <functional>
#include <map>
#include <stdexcept>
#include <string>

namespace bench
{

using OptionHandlers = std::map<std::string, std::function<void(const std::string&)>>;

/// Calls the handler of each "--name value" pair in order; an unknown name or a missing
/// value throws std::invalid_argument.
inline void parseOptions(int argc, char** argv, const OptionHandlers& handlers)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string name = argv[i];
    const auto handler = handlers.find(name);
    if (handler == handlers.end())
      throw std::invalid_argument("unknown option " + name);
    if (i + 1 >= argc)
      throw std::invalid_argument("missing value of " + name);
    handler->second(argv[++i]);
  }
}

/// Handlers that store the value in `x`.
inline std::function<void(const std::string&)> intOption(int& x)
{
  return [&x](const std::string& v) { x = std::stoi(v); };
}
inline std::function<void(const std::string&)> stringOption(std::string& x)
{
  return [&x](const std::string& v) { x = v; };
}

} // namespace bench
