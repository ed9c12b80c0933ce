// How a segment's colour and opacity are integrated (RenderOptions::integration). Each
// mode's error bound, for one piece with linear colour c_f -> c_b and optical depths
// a -> b (h = (a + b) / 2, zeta = exp(-h)), is stated in the README:
//   Exact     the closed form of psi.h (float rounding only);
//   Averaged  mean colour and mean attenuation per transfer-function piece (the
//             paper's and Bunyk's segment): opacity as Exact, colour off by
//             |c_b - c_f| |(1 + zeta) / 2 - Psi| <= |c_b - c_f| (1 - zeta) / 2;
//   PsiTable  Moreland and Angel's partial pre-integration: 1 - Psi from a 2D table
//             (psi_table.h) where h >= 0.05, Exact's series below; opacity as Exact,
//             colour off by at most |c_b - c_f| kPsiTableMaxError (1 - zeta).
#pragma once

#include <string>
#include <type_traits>

namespace vfray
{

enum class IntegrationMode
{
  Exact,
  Averaged,
  PsiTable
};

/// "exact", "averaged" or "psitable".
const char* integrationModeName(IntegrationMode m);
/// The names above, any case; throws Error otherwise.
IntegrationMode parseIntegrationMode(const std::string& name);

template <IntegrationMode M>
using ModeTag = std::integral_constant<IntegrationMode, M>;

/// Calls f(ModeTag<m>{}): a launcher's run-time mode picks a compiled specialisation.
template <class F>
decltype(auto) withIntegrationMode(IntegrationMode m, F&& f)
{
  switch (m)
  {
    case IntegrationMode::Averaged:
      return f(ModeTag<IntegrationMode::Averaged>{});
    case IntegrationMode::PsiTable:
      return f(ModeTag<IntegrationMode::PsiTable>{});
    case IntegrationMode::Exact:
      break;
  }
  return f(ModeTag<IntegrationMode::Exact>{});
}

} // namespace vfray
