# framesim_simd_flags(<var>): the compile flags for FRAMESIM_SIMD (auto | on | off).
#
# x86-64-v3 (AVX2, FMA, BMI2: Intel Haswell, AMD Zen and later) lets Eigen's fixed-size products use 4-wide fused
# multiply-adds; the per-point Hessian blocks and the 3x3 SVD are 1.3-1.5x faster (docs/performance.md, round 3).
# "auto" turns it on only when the compiler accepts -march=x86-64-v3 and the machine that builds can run it (the
# usual case: framesim is built where it runs). Binaries built with it do not run on older x86-64 CPUs.
include(CheckCXXCompilerFlag)
include(CheckCXXSourceRuns)

function(framesim_simd_flags out)
  string(TOLOWER "${FRAMESIM_SIMD}" mode)
  if(NOT mode MATCHES "^(auto|on|off)$")
    message(FATAL_ERROR "FRAMESIM_SIMD is '${FRAMESIM_SIMD}': use auto, on or off")
  endif()
  set(${out} "" PARENT_SCOPE)
  if(mode STREQUAL "off")
    message(STATUS "framesim: x86-64-v3 code off (FRAMESIM_SIMD=off)")
    return()
  endif()
  check_cxx_compiler_flag("-march=x86-64-v3" FRAMESIM_COMPILER_HAS_X86_64_V3)
  if(NOT FRAMESIM_COMPILER_HAS_X86_64_V3)
    if(mode STREQUAL "on")
      message(FATAL_ERROR "FRAMESIM_SIMD=on, but ${CMAKE_CXX_COMPILER} does not accept -march=x86-64-v3")
    endif()
    message(STATUS "framesim: x86-64-v3 code off (the compiler does not accept -march=x86-64-v3)")
    return()
  endif()
  if(mode STREQUAL "auto")
    if(CMAKE_CROSSCOMPILING)
      message(STATUS "framesim: x86-64-v3 code off (cross-compiling; FRAMESIM_SIMD=on to force it)")
      return()
    endif()
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
    check_cxx_source_runs([[
      int main() {
        __builtin_cpu_init();
        const bool v3 = __builtin_cpu_supports("avx") && __builtin_cpu_supports("avx2") &&
                        __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                        __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("f16c") &&
                        __builtin_cpu_supports("movbe");
        return v3 ? 0 : 1;
      }]] FRAMESIM_HOST_RUNS_X86_64_V3)
    if(NOT FRAMESIM_HOST_RUNS_X86_64_V3)
      message(STATUS "framesim: x86-64-v3 code off (this machine's CPU lacks AVX2/FMA/BMI2)")
      return()
    endif()
  endif()
  message(STATUS "framesim: x86-64-v3 code on (FRAMESIM_SIMD=${FRAMESIM_SIMD})")
  # No contraction of a * b + c into fused multiply-adds by the compiler: results would depend on inlining (the
  # projected tangent computed two ways differed in the last bits). Eigen still uses FMA explicitly in its products.
  set(${out} "-march=x86-64-v3;-ffp-contract=off" PARENT_SCOPE)
endfunction()
