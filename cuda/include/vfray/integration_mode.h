// How a segment's colour and opacity are integrated (RenderOptions::integration), and
// the one table of the modes. Each mode's error bound, for one piece with linear colour
// c_f -> c_b and optical depths a -> b (h = (a + b) / 2, zeta = exp(-h)), is stated in
// cuda/README.md:
//   Exact     the closed form of psi.h (float rounding only);
//   Averaged  mean colour and mean attenuation per transfer-function piece (the
//             paper's and Bunyk's segment): opacity as Exact, colour off by
//             |c_b - c_f| |(1 + zeta) / 2 - Psi| <= |c_b - c_f| (1 - zeta) / 2;
//   PsiTable  Moreland and Angel's partial pre-integration: 1 - Psi from a 2D table
//             (psi_table.h) where h >= 0.05, Exact's series below; opacity as Exact,
//             colour off by at most |c_b - c_f| kPsiTableMaxError (1 - zeta).
#pragma once

#include "vfray/enum_table.h"

#include <string>
#include <type_traits>
#include <utility>

namespace vfray
{

enum class IntegrationMode
{
  Exact,
  Averaged,
  PsiTable
};

/// Every mode, in the order of its value.
inline constexpr EnumTable<IntegrationMode, 3> kIntegrationModes{ {
  { IntegrationMode::Exact, "exact", "Exact", "Exact" },
  { IntegrationMode::Averaged, "averaged", "Averaged", "Averaged" },
  { IntegrationMode::PsiTable, "psitable", "PsiTable", "Psi Table" },
} };
static_assert(indexedByValue(kIntegrationModes), "kIntegrationModes lists the modes in the order of their values");

/// The mode's lower-case name ("exact", "averaged", "psitable").
inline const char* integrationModeName(IntegrationMode m)
{
  return enumEntry(kIntegrationModes, m).name;
}
/// Any of a mode's names (any case, spaces ignored); throws Error otherwise.
inline IntegrationMode parseIntegrationMode(const std::string& name)
{
  return parseEnum(kIntegrationModes, name, "integration mode");
}

template <IntegrationMode M>
using ModeTag = std::integral_constant<IntegrationMode, M>;

/// Calls f(ModeTag<m>{}): a launcher's run-time mode picks a compiled specialisation,
/// one for each row of kIntegrationModes.
template <std::size_t I = 0, class F>
decltype(auto) withIntegrationMode(IntegrationMode m, F&& f)
{
  if constexpr (I + 1 < kIntegrationModes.size())
    if (m != kIntegrationModes[I].value)
      return withIntegrationMode<I + 1>(m, std::forward<F>(f));
  return f(ModeTag<kIntegrationModes[I].value>{});
}

} // namespace vfray
