#include "solvers/common/sundials_support.h"

#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "solvers/common/solver_support.h"

namespace shotdyn::sundials {

std::string CallbackDiagnostics::Text() const {
  std::string text;
  for (const std::string* part : {&sundials_error, &callback_error, &nonfinite})
    if (!part->empty()) text += (text.empty() ? "" : "; ") + *part;
  return text;
}

std::string FlagName(char* (*get_name)(long int), int flag) {
  char* name = get_name(flag);  // malloc'd by SUNDIALS
  std::string result = name != nullptr ? name : ("flag " + std::to_string(flag));
  std::free(name);
  return result;
}

Vector MakeSerialVector(std::span<const double> values, const Context& context) {
  Vector v = MakeSerialVector(static_cast<sunindextype>(values.size()), context);
  std::copy(values.begin(), values.end(), View(v.Get(), values.size()).begin());
  return v;
}

Vector MakeToleranceVector(const DaeSystem& system, const SolverOptions& options, double multiplier_atol,
                           const Context& context) {
  return MakeSerialVector(solver_support::AbsoluteTolerances(system, options, multiplier_atol), context);
}

void WritePattern(const CscPattern& pattern, SUNMatrix matrix) {
  std::copy(pattern.ColumnPointers().begin(), pattern.ColumnPointers().end(), SUNSparseMatrix_IndexPointers(matrix));
  std::copy(pattern.RowIndices().begin(), pattern.RowIndices().end(), SUNSparseMatrix_IndexValues(matrix));
}

Matrix MakeSparseMatrix(const CscPattern& pattern, const Context& context) {
  const sunindextype n = pattern.Rows();
  Matrix matrix =
      CheckCreated(Matrix(SUNSparseMatrix(n, n, pattern.NonZeros(), CSC_MAT, context.Get())), "SUNSparseMatrix");
  WritePattern(pattern, matrix.Get());
  return matrix;
}

LinearSolver MakeKluSolver(N_Vector like, const Matrix& matrix, int ordering, const Context& context) {
  LinearSolver solver = CheckCreated(LinearSolver(SUNLinSol_KLU(like, matrix.Get(), context.Get())), "SUNLinSol_KLU");
  Check(SUNLinSol_KLUSetOrdering(solver.Get(), ordering), "SUNLinSol_KLUSetOrdering");
  return solver;
}

}  // namespace shotdyn::sundials
