#pragma once
// Hand-vectorised histogram and photometric passes (Google Highway). Each is
// compiled for every instruction set the build targets (on x86: AVX-512,
// AVX2, SSE4, SSSE3 and a scalar fallback) and picks the best one the CPU
// runs, at run time. They fill exactly the outputs of their scalar
// references (histogramPassScalar, photometricPassScalar) up to float
// rounding: arithmetic is in float, and partial sums are moved into double
// often enough to keep ~1e-6 relative accuracy (tests hold them to 1e-5;
// for a histogram window whose pixels all share one grey level, the worst
// case, to 1e-4 of the sum of the terms' magnitudes).
//
// No Highway header leaks from here. Calls never allocate: the caller
// allocates `...ScratchFloats(in)` floats once per configuration (image
// size; any alignment) and passes them to every call. Calls on distinct
// scratch buffers may run concurrently.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "histvs_kernels/histogram_pass.hpp"
#include "histvs_kernels/photometric_pass.hpp"

namespace histvs::kernels {

// Floats of scratch histogramPass needs for this input; depends only on the
// image width.
std::size_t histogramScratchFloats(const HistogramPassInput& in);

// Same table as histogramPassScalar (tableSize(in) doubles, laid out the
// same way). Window weights are read as doubles and rounded to float. With
// in.float_image set, this is the scalar reference.
//
// Parts, for running one pass on several threads: the pass shares the work
// out into `parts` runs of about equal cost (keeping windows that share their
// columns together, which the pass walks as one) and computes run `part`
// only. Calls on parts 0 .. parts - 1 (each with its own scratch) may run
// concurrently on one table; each overwrites the table rows of the windows
// it ends and leaves every other row untouched. With `join` (at least
// histogramJoinDoubles(in, parts) doubles, shared by the parts), the kernel
// form at constant depth may also cut a window at its split row
// (Window::v_split) between two parts, each handing its half over in `join`;
// histogramPassJoin then ends those windows, after every part has run.
// Without `join`, parts are cut only between windows. Either way a window's
// rows do not depend, bit for bit, on `parts`, nor on which other windows
// are in the call.
//
// Returns how many windows the part ended (wrote its table rows whole; with
// one part, every window), and lists them in `ended` (room for
// in.window_count) unless it is null, so that a caller may read them on the
// part's thread, while the table is in its caches; the windows no part
// ended are the cut ones.
int histogramPass(const HistogramPassInput& in, double* table, float* scratch, int part = 0, int parts = 1,
                  double* join = nullptr, int* ended = nullptr);

// Doubles of `join` that `parts` parts of histogramPass may hand over: two
// level tables (16 KB each) per window they cut; 0 when they cut none.
std::size_t histogramJoinDoubles(const HistogramPassInput& in, int parts);

// Ends the windows the parts of histogramPass cut, from `join`; a no-op when
// they cut none or `join` is null.
void histogramPassJoin(const HistogramPassInput& in, double* table, const double* join, int parts);

// Floats of scratch photometricPass needs; currently 0 (scratch may then be
// null), kept so that callers need not change if that ever changes.
std::size_t photometricScratchFloats(const PhotometricPassInput& in);

// Same normal equations as photometricPassScalar.
void photometricPass(const PhotometricPassInput& in, PhotometricNormalEquations* out, float* scratch);

// The robust photometric pass (photometric_pass.hpp): the same histogram as
// photometricErrorHistogramScalar (exactly), and the same normal equations
// as robustPhotometricPassScalar. `scratch` as for photometricPass.
void photometricErrorHistogram(const PhotometricPassInput& in, PhotometricErrorHistogram* out);
// The same counts as photometricScaleCountsScalar (exactly).
void photometricScaleCounts(const PhotometricPassInput& in, int median, int mad, TukeyScaleCounts* out);
void robustPhotometricPass(const PhotometricPassInput& in, const TukeyScale& scale, PhotometricNormalEquations* out,
                           float* scratch);

// Target control, for tests and benchmarks. Not thread-safe: it changes the
// process-wide choice that every vectorised pass dispatches on.
struct SimdTarget {
  std::int64_t id = 0;         // Highway's target bit (HWY_AVX2, ...)
  std::string name;            // "AVX3", "AVX2", "SSE4", "SSSE3", "EMU128", "SCALAR"
  bool cpu_supported = false;  // whether this CPU can run it
};

// Every target compiled into the passes, best first.
std::vector<SimdTarget> compiledTargets();

// Makes the passes run `id`, one of compiledTargets(); returns false, and
// changes nothing, when the CPU cannot run it or it is not compiled.
bool forceTarget(std::int64_t id);

// Back to the best target the CPU supports.
void resetTarget();

// Name of the target the passes dispatch to now (asks the dispatcher).
std::string activeTarget();

}  // namespace histvs::kernels
