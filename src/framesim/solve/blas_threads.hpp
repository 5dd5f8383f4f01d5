#pragma once
/// The thread count of the BLAS under CHOLMOD's supernodal factorisation (Debian's default is OpenBLAS, which starts
/// one thread per core of its own, besides TBB's).

namespace framesim::solve {

/// Sets the BLAS's thread count when it is OpenBLAS (found at run time; any other BLAS is left alone, false).
/// A one-thread run should call it with 1: otherwise OpenBLAS still factorises on every core, and its threaded
/// routines allocate their job arrays in every factorisation.
bool set_blas_threads(int threads);

/// The BLAS's thread count, or 0 when it is not OpenBLAS.
int blas_threads();

} // namespace framesim::solve
