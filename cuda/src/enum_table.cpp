// Name matching and listing for the enumeration tables (enum_table.h).
#include "vfray/enum_table.h"

#include <cctype>

namespace vfray::detail
{

bool sameEnumName(const std::string& text, const char* name)
{
  auto skip = [](char c) { return c == ' ' || c == '_'; };
  std::size_t i = 0, j = 0;
  while (true)
  {
    while (i < text.size() && skip(text[i]))
      ++i;
    while (name[j] != '\0' && skip(name[j]))
      ++j;
    if (i == text.size() || name[j] == '\0')
      return i == text.size() && name[j] == '\0';
    if (std::tolower(static_cast<unsigned char>(text[i])) != std::tolower(static_cast<unsigned char>(name[j])))
      return false;
    ++i;
    ++j;
  }
}

std::string enumNames(const char* const* names, std::size_t n)
{
  std::string s;
  for (std::size_t i = 0; i < n; ++i)
    s += (i ? ", " : "") + std::string(names[i]);
  return s;
}

} // namespace vfray::detail
