// Threading options for OIIO::parallel_for over rows or bands. OIIO's default paropt does not
// split a range below 1024 items per thread, which keeps a loop over 1080 rows on one thread:
// our items are whole rows or bands, so every item may go to its own thread.
#pragma once

#include <OpenImageIO/parallel.h>

namespace otm {

inline OIIO::paropt par(int nthreads) { return OIIO::paropt(nthreads, OIIO::paropt::SplitDir::Y, 1); }

}  // namespace otm
