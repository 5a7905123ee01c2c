// dense.csv: the dense check's samples and values (solver/dense_check.h).
#pragma once

#include <string>

#include "vertebra/solver/dense_check.h"

namespace vertebra {

// Header `t,<family>,...` (present families, in DenseFamily order), one row
// per sample (a knot appears twice: left-hand limit first), shortest
// round-trip decimals.
std::string DenseCsvText(const DenseCheck& check);

}  // namespace vertebra
