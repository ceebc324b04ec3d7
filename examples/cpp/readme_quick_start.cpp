// The C++ excerpt of the README (section "C and C++: the C API") as the body of main:
// `make capi` extracts it into target/capi/readme_quick_start.inc, compiles this file with
// -Werror and runs it, so the README's code is code that works.
#include <vector>

#include "toppath.h"

int main() {
#include "readme_quick_start.inc"
  return status == TOPPATH_STATUS_CERTIFIED && T > 0.0 ? 0 : 1;
}
