// The Psi table of PsiTable mode.
#include "vfray/psi_table.h"

#include <cmath>
#include <limits>

namespace vfray
{

namespace
{
/// The depth at table coordinate g: t = g / (1 - g)^2, infinite at g = 1.
double depthAt(int i)
{
  if (i >= kPsiTableCells)
    return std::numeric_limits<double>::infinity();
  const double g = double(i) / kPsiTableCells;
  return g / ((1.0 - g) * (1.0 - g));
}

std::vector<float> buildPsiTable()
{
  const int n1 = kPsiTableCells + 1;
  std::vector<double> t(static_cast<std::size_t>(n1));
  for (int i = 0; i < n1; ++i)
    t[std::size_t(i)] = depthAt(i);
  std::vector<float> front(std::size_t(n1) * std::size_t(n1));
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n1; ++j)
      front[std::size_t(i) * n1 + std::size_t(j)] = float(pieceWeights(t[std::size_t(i)], t[std::size_t(j)]).front);
  return front;
}
} // namespace

const std::vector<float>& psiTable()
{
  static const std::vector<float> table = buildPsiTable();
  return table;
}

} // namespace vfray
