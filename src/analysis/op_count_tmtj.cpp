// Table 11.1 counted: TMTJ with CountingScalar, N = 1..8 fixed-size and dynamic-size.
// One file per law family so that the build compiles the families side by side.
#include "op_count_run.hpp"

namespace tmtj::opcount::detail {

template LawOpCount count_family<Family::tmtj>(CountedLaw, int, GainPath, Sizing);

}  // namespace tmtj::opcount::detail
