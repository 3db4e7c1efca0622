#pragma once
// OpenBLAS (CHOLMOD's BLAS) starts one thread per core. Sinew parallelizes
// above it (sensitivity workers), and on meshes of a few thousand nodes one
// BLAS thread factorizes as fast as two (PLATFORM.md), so the executables pin it
// to one thread. Does nothing when the BLAS in use is not OpenBLAS.
namespace sinew {

// sets OpenBLAS's thread count; returns false if OpenBLAS is not loaded
bool set_blas_threads(int threads);
// OpenBLAS's current thread count, or -1 if OpenBLAS is not loaded
int blas_threads();

}  // namespace sinew
