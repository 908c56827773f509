// Table 11.1 counted: MB (both forms: one MbLaw class) with CountingScalar, fixed size N = 6, 7.
// MB's sizes are spread over three files so that the build compiles them side by side.
#include "op_count_run.hpp"

namespace tmtj::opcount::detail {

template LawOpCount count_sized<Family::mb, 6>(CountedLaw, int, GainPath);
template LawOpCount count_sized<Family::mb, 7>(CountedLaw, int, GainPath);

}  // namespace tmtj::opcount::detail
