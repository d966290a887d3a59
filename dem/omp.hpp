// OpenMP where the compiler has it, and a serial build otherwise (the fuzz
// preset's clang may lack libomp): DEMLAB_OMP(...) is `#pragma omp ...` or
// nothing. The many-body loops give the same result either way (granular.hpp).
#pragma once

#ifdef _OPENMP
#include <omp.h>
#define DEMLAB_PRAGMA(x) _Pragma(#x)
#define DEMLAB_OMP(x) DEMLAB_PRAGMA(omp x)
#else
#define DEMLAB_OMP(x)
#endif

namespace demlab::dem {

inline constexpr bool have_openmp =
#ifdef _OPENMP
    true;
#else
    false;
#endif

inline int thread_index() {
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}
inline int thread_count() {
#ifdef _OPENMP
    return omp_get_num_threads();
#else
    return 1;
#endif
}

} // namespace demlab::dem
