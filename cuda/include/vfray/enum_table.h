// One table per enumeration of the library's choices (integration modes, backends,
// schedules): each value once, with every name it goes by. The parsers, the VTK
// mapper's SetXToY methods and GetXAsString, the ParaView plugin's XML, the tests and
// the benchmarks all read these tables instead of listing the values again.
#pragma once

#include "vfray/error.h"

#include <array>
#include <cstddef>
#include <string>

namespace vfray
{

template <class E>
struct EnumEntry
{
  E value;
  const char* name;    ///< the library's and the command lines' name, lower case
  const char* vtkName; ///< VTK's: SetXTo<vtkName>(), GetXAsString()
  const char* label;   ///< ParaView's property text
};

template <class E, std::size_t N>
using EnumTable = std::array<EnumEntry<E>, N>;

/// Whether each row's value is its index, so a VTK int property is the row's index.
template <class E, std::size_t N>
constexpr bool indexedByValue(const EnumTable<E, N>& t)
{
  for (std::size_t i = 0; i < N; ++i)
    if (static_cast<std::size_t>(t[i].value) != i)
      return false;
  return true;
}

namespace detail
{
/// Case-insensitive, spaces and underscores ignored: "Psi Table" is "psitable".
bool sameEnumName(const std::string& text, const char* name);
/// "a, b, c" of the rows' lower-case names.
std::string enumNames(const char* const* names, std::size_t n);
} // namespace detail

/// The row of v (the table is indexed by value).
template <class E, std::size_t N>
constexpr const EnumEntry<E>& enumEntry(const EnumTable<E, N>& t, E v)
{
  return t[static_cast<std::size_t>(v)];
}

/// The rows' values in order, for loops over every value: `for (E v : enumValues(t))`.
template <class E, std::size_t N>
constexpr std::array<E, N> enumValues(const EnumTable<E, N>& t)
{
  std::array<E, N> values{};
  for (std::size_t i = 0; i < N; ++i)
    values[i] = t[i].value;
  return values;
}

/// The value whose name, VTK name or label is `text`; false if none is.
template <class E, std::size_t N>
bool findEnum(const EnumTable<E, N>& t, const std::string& text, E& value)
{
  for (const EnumEntry<E>& e : t)
    if (detail::sameEnumName(text, e.name) || detail::sameEnumName(text, e.vtkName) ||
      detail::sameEnumName(text, e.label))
    {
      value = e.value;
      return true;
    }
  return false;
}

/// The rows' names as "a, b, c", for messages and help texts.
template <class E, std::size_t N>
std::string enumNames(const EnumTable<E, N>& t)
{
  std::array<const char*, N> names{};
  for (std::size_t i = 0; i < N; ++i)
    names[i] = t[i].name;
  return detail::enumNames(names.data(), N);
}

/// As findEnum; throws Error naming `what` and the accepted names otherwise.
template <class E, std::size_t N>
E parseEnum(const EnumTable<E, N>& t, const std::string& text, const char* what)
{
  E value{};
  if (!findEnum(t, text, value))
    throw Error("unknown " + std::string(what) + " '" + text + "' (" + enumNames(t) + ")");
  return value;
}

} // namespace vfray
