// Table 11.1 counted: MB (both forms: one MbLaw class) with CountingScalar: the dispatch over
// N, fixed size N = 8 and dynamic size (N = 1..7 are in op_count_mb_n1to5.cpp and
// op_count_mb_n6to7.cpp).
#include "op_count_run.hpp"

namespace tmtj::opcount::detail {

template LawOpCount count_family<Family::mb>(CountedLaw, int, GainPath, Sizing);

}  // namespace tmtj::opcount::detail
