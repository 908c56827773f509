// Table 11.1 counted: MB (both forms: one MbLaw class) with CountingScalar, fixed size N = 1..5.
// MB's sizes are spread over three files so that the build compiles them side by side.
#include "op_count_run.hpp"

namespace tmtj::opcount::detail {

template LawOpCount count_sized<Family::mb, 1>(CountedLaw, int, GainPath);
template LawOpCount count_sized<Family::mb, 2>(CountedLaw, int, GainPath);
template LawOpCount count_sized<Family::mb, 3>(CountedLaw, int, GainPath);
template LawOpCount count_sized<Family::mb, 4>(CountedLaw, int, GainPath);
template LawOpCount count_sized<Family::mb, 5>(CountedLaw, int, GainPath);

}  // namespace tmtj::opcount::detail
